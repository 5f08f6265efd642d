// Shared by the tests of the public Renderer (voxstore/render.h): a volume ingested as step 0 of a
// store in memory, a 2D transfer function, and frame equality.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "voxstore/image.h"
#include "voxstore/store.h"

namespace voxstore::testing {

// Two widgets over a uint8 volume: a Gaussian around value 170 at low gradient, a faint box.
inline constexpr char kWidgetsTransferFunction[] = R"({"type":"2d","widgets":[
    {"kind":"gaussian","center":[170,20],"width":[12,15],"color":[1,0.5,0.2],"opacity":0.6},
    {"kind":"box","value":[60,90],"gradient":[0,1e9],"color":[0.2,0.4,1],"opacity":0.05}]})";

// `source` ingested as time step 0 of a new store at `path` on `fs`, opened.
inline std::shared_ptr<const Step> IngestedStep(FileSystem* fs, const std::string& path, VolumeSource* source) {
  auto store = Store::Create(path, fs);
  EXPECT_TRUE(store.ok()) << store.status().message();
  if (!store.ok()) return nullptr;
  auto ingested = (*store)->Ingest(0, source, IngestOptions{});
  EXPECT_TRUE(ingested.ok()) << ingested.status().message();
  auto step = (*store)->OpenStep(0);
  EXPECT_TRUE(step.ok()) << step.status().message();
  return step.ok() ? *step : nullptr;
}

inline void ExpectSameImage(const Image& a, const Image& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_EQ(a.depth, b.depth);
}

}  // namespace voxstore::testing
