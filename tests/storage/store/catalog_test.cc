#include "storage/store/catalog.h"

#include <gtest/gtest.h>

#include "storage/store/blob_file.h"
#include "tests/support/test_support.h"

namespace voxstore {
namespace {

StoreDescription Description(Dims dims = {64, 64, 64}, ScalarType type = ScalarType::kUint8) {
  StoreDescription d;
  d.volume.dims = dims;
  d.volume.type = type;
  d.volume.spacing = {1.0, 0.5, 2.25};
  d.metacell_size = 8;
  d.partitions = 1;
  d.compression = Compression::kZstd;
  return d;
}

TimeStepEntry Entry(const StepWriter& step, uint64_t metacells) {
  TimeStepEntry e;
  e.timestep = step.timestep;
  e.directory = step.directory;
  e.stats.metacells = metacells;
  e.stats.distinct_intervals = metacells / 2;
  e.stats.distinct_endpoints = 77;
  e.stats.index_bytes = 1234;
  e.stats.standard_index_bytes = 99999;
  e.stats.data_bytes = 1 << 20;
  e.stats.raw_bytes = 3 << 20;
  e.stats.record_bytes = 735;
  e.stats.extra = {{"encode_seconds", 0.25}, {"constant_metacells", 12}};
  return e;
}

// Begins a step, writes one file in it and publishes it.
TimeStepEntry Publish(FileSystem* fs, Catalog* catalog, int64_t t, uint64_t metacells) {
  auto step = catalog->BeginStep(t);
  EXPECT_TRUE(step.ok()) << step.status().message();
  EXPECT_TRUE(WriteBlobFile(fs, JoinPath(step->path, "index"), "citree", "tree " + std::to_string(metacells)).ok());
  const TimeStepEntry e = Entry(*step, metacells);
  Status s = catalog->PublishStep(e, &*step);
  EXPECT_TRUE(s.ok()) << s.message();
  return e;
}

class CatalogTest : public ::testing::Test {
 protected:
  std::unique_ptr<FileSystem> fs_ = NewMemoryFileSystem();
  const std::string dir_ = "/data/store";
};

TEST_F(CatalogTest, OpenReadsBackTheDescriptionAndEveryPublishedStep) {
  auto catalog = Catalog::Create(fs_.get(), dir_, Description());
  ASSERT_TRUE(catalog.ok()) << catalog.status().message();
  EXPECT_TRUE(catalog->timesteps().empty());
  const TimeStepEntry a = Publish(fs_.get(), &*catalog, 7, 100);
  const TimeStepEntry b = Publish(fs_.get(), &*catalog, 2, 200);
  EXPECT_EQ(a.directory, "t000007-000001");
  EXPECT_EQ(catalog->timesteps(), (std::vector<int64_t>{2, 7}));

  auto opened = Catalog::Open(fs_.get(), dir_);
  ASSERT_TRUE(opened.ok()) << opened.status().message();
  EXPECT_EQ(opened->description(), Description());
  EXPECT_EQ(opened->entries(), (std::vector<TimeStepEntry>{b, a}));
  ASSERT_TRUE(opened->Find(7).has_value());
  EXPECT_EQ(*opened->Find(7), a);
  EXPECT_FALSE(opened->Find(3).has_value());
  auto blob = ReadBlobFile(fs_.get(), JoinPath(opened->StepPath(a), "index"), "citree");
  ASSERT_TRUE(blob.ok());
  EXPECT_EQ(*blob, "tree 100");
}

TEST_F(CatalogTest, CatalogJsonHoldsTheKeysToolsReadAndEndsInANewline) {
  auto catalog = Catalog::Create(fs_.get(), dir_, Description());
  ASSERT_TRUE(catalog.ok());
  Publish(fs_.get(), &*catalog, 0, 10);
  auto text = ReadFileToString(fs_.get(), JoinPath(dir_, "catalog.json"));
  ASSERT_TRUE(text.ok());
  for (const char* key : {"\"format\": \"voxstore\"", "\"format_version\": 1", "\"dims\"", "\"type\": \"uint8\"",
                          "\"metacell_size\": 8", "\"partitions\": 1", "\"compression\": \"zstd\"", "\"timesteps\"",
                          "\"directory\": \"t000000-000001\"", "\"metacells\": 10", "\"distinct_endpoints\": 77",
                          "\"standard_index_bytes\": 99999", "\"encode_seconds\": 0.25"}) {
    EXPECT_NE(text->find(key), std::string::npos) << key;
  }
  EXPECT_EQ(text->back(), '\n');
  EXPECT_FALSE(fs_->FileExists(JoinPath(dir_, "catalog.json.tmp")));
}

TEST_F(CatalogTest, ReplacingAStepWritesANewGenerationAndRemovesTheOldOne) {
  auto catalog = Catalog::Create(fs_.get(), dir_, Description());
  ASSERT_TRUE(catalog.ok());
  const TimeStepEntry first = Publish(fs_.get(), &*catalog, 3, 1);
  const TimeStepEntry second = Publish(fs_.get(), &*catalog, 3, 2);
  EXPECT_EQ(first.directory, "t000003-000001");
  EXPECT_EQ(second.directory, "t000003-000002");
  EXPECT_FALSE(fs_->IsDirectory(JoinPath(dir_, first.directory)));
  EXPECT_FALSE(fs_->FileExists(JoinPath(dir_, first.directory + "/index")));
  auto opened = Catalog::Open(fs_.get(), dir_);
  ASSERT_TRUE(opened.ok());
  EXPECT_EQ(opened->entries(), (std::vector<TimeStepEntry>{second}));
}

TEST_F(CatalogTest, UnpublishedDirectoriesAreIgnoredThenRemovedByTheNextWriter) {
  {
    auto catalog = Catalog::Create(fs_.get(), dir_, Description());
    ASSERT_TRUE(catalog.ok());
    Publish(fs_.get(), &*catalog, 1, 1);
  }
  // What an ingest killed before publishing leaves: its directory, files and an unlocked writer.lock
  // (the kernel released the dead process's lock).
  const std::string killed = JoinPath(dir_, "t000005-000001");
  ASSERT_TRUE(fs_->CreateDirs(killed).ok());
  ASSERT_TRUE(WriteBlobFile(fs_.get(), JoinPath(killed, "index"), "citree", "partial").ok());
  ASSERT_TRUE(WriteFileAtomically(fs_.get(), JoinPath(killed, kWriterLockFileName), "").ok());
  ASSERT_TRUE(fs_->CreateDirs(JoinPath(dir_, "notes")).ok());  // not a step directory: left alone
  auto catalog = Catalog::Open(fs_.get(), dir_);
  ASSERT_TRUE(catalog.ok());
  EXPECT_EQ(catalog->timesteps(), (std::vector<int64_t>{1}));
  auto in_progress = catalog->BeginStep(9);  // begun in this session: must survive other publishes
  ASSERT_TRUE(in_progress.ok());
  EXPECT_FALSE(fs_->IsDirectory(killed));  // the dead writer's directory went with the next BeginStep
  auto retry = catalog->BeginStep(5);
  ASSERT_TRUE(retry.ok());
  EXPECT_EQ(fs_->ListDir(retry->path).value(), std::vector<std::string>{kWriterLockFileName});  // fresh
  ASSERT_TRUE(catalog->PublishStep(Entry(*retry, 5), &*retry).ok());
  EXPECT_EQ(catalog->timesteps(), (std::vector<int64_t>{1, 5}));
  EXPECT_TRUE(fs_->IsDirectory(in_progress->path));
  EXPECT_TRUE(fs_->IsDirectory(JoinPath(dir_, "notes")));
  EXPECT_TRUE(fs_->IsDirectory(JoinPath(dir_, "t000001-000001")));
}

TEST_F(CatalogTest, ADifferentDatasetIsRefused) {
  ASSERT_TRUE(Catalog::Create(fs_.get(), dir_, Description()).ok());
  auto other = Catalog::Create(fs_.get(), dir_, Description({32, 32, 32}, ScalarType::kUint16));
  ASSERT_FALSE(other.ok());
  EXPECT_EQ(other.status().message(),
            "store /data/store: grid 64x64x64 uint8 differs from the input's 32x32x32 uint16");
  StoreDescription m = Description();
  m.metacell_size = 4;
  EXPECT_EQ(Catalog::Create(fs_.get(), dir_, m).status().message(),
            "store /data/store: metacell size 8 differs from the input's 4");
  StoreDescription c = Description();
  c.compression = Compression::kNone;
  EXPECT_EQ(Catalog::Create(fs_.get(), dir_, c).status().message(),
            "store /data/store: compression zstd differs from the input's none");
  EXPECT_TRUE(Catalog::Create(fs_.get(), dir_, Description()).ok());  // the same dataset reopens
}

TEST_F(CatalogTest, ADirectoryThatIsNotAStoreIsNamed) {
  ASSERT_TRUE(fs_->CreateDirs("/data/plain").ok());
  auto r = Catalog::Open(fs_.get(), "/data/plain");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), Status::Code::kNotFound);
  EXPECT_EQ(r.status().message(), "/data/plain: not a voxstore store (no catalog.json)");
  EXPECT_EQ(Catalog::Open(fs_.get(), "/data/none").status().message(),
            "/data/none: not a voxstore store (no such directory)");
}

TEST_F(CatalogTest, KeepsTheSourcesWorldFrameAndRescale) {
  StoreDescription d = Description();
  d.volume.world = WorldFrame{{-0.8, 0.1, 0, 12.5, 0, 1.1, 0.3, -40, 0, 0, 2.5, 7.25}, "RAS"};
  d.volume.rescale = ValueRescale{0.5, -1024};
  ASSERT_TRUE(Catalog::Create(fs_.get(), dir_, d).ok());
  auto opened = Catalog::Open(fs_.get(), dir_);
  ASSERT_TRUE(opened.ok()) << opened.status().message();
  EXPECT_EQ(opened->description().volume.world, d.volume.world);
  EXPECT_EQ(opened->description().volume.rescale, d.volume.rescale);
  EXPECT_EQ(VoxelToWorld(opened->description().volume), d.volume.world->voxel_to_world);

  const std::string path = JoinPath(dir_, "catalog.json");
  auto text = ReadFileToString(fs_.get(), path);
  ASSERT_TRUE(text.ok());
  const std::pair<std::string, std::string> cases[] = {
      {"\"voxel_to_world\": [", "\"voxel_to_world\": [\"x\", "},
      {"\"space\": \"RAS\"", "\"space\": 3"},
      {"\"rescale\": [", "\"rescale\": [1, "},
  };
  const std::string wants[] = {path + ": field 'world.voxel_to_world' must be an array of 12 finite numbers",
                               path + ": field 'world.space' must be a string",
                               path + ": field 'rescale' must be an array of 2 finite numbers"};
  for (size_t i = 0; i < std::size(cases); ++i) {
    std::string t = *text;
    const size_t at = t.find(cases[i].first);
    ASSERT_NE(at, std::string::npos) << cases[i].first << " in " << t;
    t.replace(at, cases[i].first.size(), cases[i].second);
    ASSERT_TRUE(WriteFileAtomically(fs_.get(), path, t).ok());
    auto r = Catalog::Open(fs_.get(), dir_);
    ASSERT_FALSE(r.ok()) << wants[i];
    EXPECT_EQ(r.status().message(), wants[i]);
  }
}

TEST_F(CatalogTest, AStoreWithoutSourceMetadataHasVoxelTimesSpacingAsItsWorld) {
  ASSERT_TRUE(Catalog::Create(fs_.get(), dir_, Description()).ok());
  auto opened = Catalog::Open(fs_.get(), dir_);
  ASSERT_TRUE(opened.ok());
  EXPECT_FALSE(opened->description().volume.world.has_value());
  EXPECT_FALSE(opened->description().volume.rescale.has_value());
  EXPECT_EQ(VoxelToWorld(opened->description().volume),
            (std::array<double, 12>{1.0, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 2.25, 0}));
}

TEST_F(CatalogTest, BadCatalogJsonNamesTheFileAndTheField) {
  auto catalog = Catalog::Create(fs_.get(), dir_, Description());
  ASSERT_TRUE(catalog.ok());
  Publish(fs_.get(), &*catalog, 0, 10);
  auto text = ReadFileToString(fs_.get(), JoinPath(dir_, "catalog.json"));
  ASSERT_TRUE(text.ok());
  const std::string path = JoinPath(dir_, "catalog.json");
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = *text;
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) t.replace(at, from.size(), to);
    return t;
  };
  const std::pair<std::string, std::string> cases[] = {
      {text->substr(0, 40), path + ": malformed JSON at byte 41"},
      {"[1, 2]", path + ": malformed catalog (expected a JSON object)"},
      {with("\"dims\"", "\"dimz\""), path + ": missing field 'dims'"},
      {with("\"uint8\"", "\"uint7\""), path + ": field 'type' must be one of uint8, uint16, int16, float32 (got 'uint7')"},
      {with("\"metacell_size\": 8", "\"metacell_size\": 5"), path + ": field 'metacell_size' must be 4, 8 or 16"},
      {with("\"compression\": \"zstd\"", "\"compression\": \"lz4\""),
       path + ": field 'compression' must be none or zstd (got 'lz4')"},
      {with("\"data_bytes\": 1048576", "\"data_bytes\": \"big\""),
       path + ": field 'timesteps[0].data_bytes' must be a non-negative integer"},
      {with("\"t000000-000001\"", "\"../etc\""),
       path + ": field 'timesteps[0].directory' must be a step directory name of time step 0 (got '../etc')"},
      {with("\"encode_seconds\": 0.25", "\"encode_seconds\": []"),
       path + ": field 'timesteps[0].stats.encode_seconds' must be a number"},
      {with("\"format_version\": 1", "\"format_version\": 2"),
       path + ": format_version 2 is not supported (expected 1)"},
      {with("\"format\": \"voxstore\"", "\"format\": \"other\""),
       path + ": field 'format' must be \"voxstore\" (got 'other')"},
      {with("\"format_version\": 1", "\"format_version\": 1e999"), path + ": malformed JSON (a number out of range)"},
  };
  for (const auto& [json, want] : cases) {
    ASSERT_TRUE(WriteFileAtomically(fs_.get(), path, json).ok());
    auto r = Catalog::Open(fs_.get(), dir_);
    ASSERT_FALSE(r.ok()) << want;
    EXPECT_EQ(r.status().message(), want);
  }
}

TEST_F(CatalogTest, PublishRejectsDirectoriesThatDoNotFitTheStep) {
  auto catalog = Catalog::Create(fs_.get(), dir_, Description());
  ASSERT_TRUE(catalog.ok());
  auto step = catalog->BeginStep(4);
  ASSERT_TRUE(step.ok());
  TimeStepEntry wrong = Entry(*step, 1);
  wrong.timestep = 5;
  EXPECT_EQ(catalog->PublishStep(wrong).message(),
            "store /data/store: 't000004-000001' is not a step directory of time step 5");
  TimeStepEntry missing = Entry(*step, 1);
  missing.directory = "t000004-000009";
  EXPECT_EQ(catalog->PublishStep(missing).code(), Status::Code::kNotFound);
  EXPECT_FALSE(catalog->BeginStep(-1).ok());
  EXPECT_FALSE(catalog->BeginStep(kMaxTimestep + 1).ok());
  EXPECT_TRUE(catalog->timesteps().empty());
}

TEST(CatalogPosixTest, PublishesOnARealDirectory) {
  testing::ScratchDir scratch;
  const std::string dir = scratch.File("store");
  auto catalog = Catalog::Create(DefaultFileSystem(), dir, Description());
  ASSERT_TRUE(catalog.ok()) << catalog.status().message();
  const TimeStepEntry a = Publish(DefaultFileSystem(), &*catalog, 0, 1);
  const TimeStepEntry b = Publish(DefaultFileSystem(), &*catalog, 0, 2);
  auto opened = Catalog::Open(DefaultFileSystem(), dir);
  ASSERT_TRUE(opened.ok());
  EXPECT_EQ(opened->entries(), (std::vector<TimeStepEntry>{b}));
  EXPECT_FALSE(DefaultFileSystem()->IsDirectory(JoinPath(dir, a.directory)));
  auto names = DefaultFileSystem()->ListDir(dir);
  ASSERT_TRUE(names.ok());
  EXPECT_EQ(*names, (std::vector<std::string>{"catalog.json", "catalog.lock", "t000000-000002"}));
}

TEST(StepDirectoryNameTest, FormatsAndParsesSixDigitFields) {
  EXPECT_EQ(StepDirectoryName(3, 2), "t000003-000002");
  EXPECT_EQ(StepDirectoryName(999999, 1234567), "t999999-1234567");
  int64_t t = 0;
  uint64_t g = 0;
  ASSERT_TRUE(ParseStepDirectoryName("t000042-000017", &t, &g));
  EXPECT_EQ(t, 42);
  EXPECT_EQ(g, 17u);
  for (const char* bad : {"t42-1", "t000042_000017", "x000042-000017", "t000042-00017", "t00004a-000017",
                          "t000042-000017x", "t000042-99999999999999999999"}) {
    EXPECT_FALSE(ParseStepDirectoryName(bad, &t, &g)) << bad;
  }
}

}  // namespace
}  // namespace voxstore
