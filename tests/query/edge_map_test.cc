// EdgeMap against std::unordered_map as the oracle: random inserts, lookups and erases (which
// exercise the backward-shift deletion across wrap-around and growth).
#include "query/edge_map.h"

#include <gtest/gtest.h>

#include <random>
#include <unordered_map>

namespace voxstore::query {
namespace {

TEST(EdgeMapTest, AgreesWithUnorderedMapUnderRandomInsertsAndErases) {
  EdgeMap<uint32_t> map;
  std::unordered_map<uint64_t, uint32_t> oracle;
  std::mt19937_64 rng(7);
  for (int step = 0; step < 200000; ++step) {
    const uint64_t key = rng() % 5000 * 3 + rng() % 3;  // collisions and reuse of keys
    switch (rng() % 3) {
      case 0: {
        const uint32_t value = static_cast<uint32_t>(step);
        const auto [got, inserted] = map.Insert(key, value);
        const auto [want, want_inserted] = oracle.try_emplace(key, value);
        ASSERT_EQ(inserted, want_inserted);
        ASSERT_EQ(*got, want->second);
        break;
      }
      case 1:
        map.Erase(key);
        oracle.erase(key);
        break;
      default: {
        const uint32_t* got = map.Find(key);
        const auto want = oracle.find(key);
        ASSERT_EQ(got != nullptr, want != oracle.end());
        if (got != nullptr) {
          ASSERT_EQ(*got, want->second);
        }
      }
    }
    ASSERT_EQ(map.size(), oracle.size());
  }
  for (const auto& [key, value] : oracle) {
    const uint32_t* got = map.Find(key);
    ASSERT_NE(got, nullptr);
    EXPECT_EQ(*got, value);
  }
}

TEST(EdgeMapTest, FoundValuesCanBeUpdatedInPlaceAndClearEmptiesTheMap) {
  EdgeMap<uint32_t> map;
  for (uint64_t key = 0; key < 1000; ++key) map.Insert(key * 3 + 1, 1);
  *map.Find(301) += 5;
  EXPECT_EQ(*map.Find(301), 6u);
  map.Clear();
  EXPECT_TRUE(map.empty());
  EXPECT_EQ(map.Find(301), nullptr);
  EXPECT_TRUE(map.Insert(301, 2).second);
}

}  // namespace
}  // namespace voxstore::query
