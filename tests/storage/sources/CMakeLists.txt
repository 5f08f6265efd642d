# Tests of storage/sources: voxstore_test(name file.cc voxstore_storage).
add_library(voxstore_sources_test_util STATIC source_test_util.cc)
target_link_libraries(voxstore_sources_test_util PUBLIC voxstore_test_support GTest::gtest
  PRIVATE ZLIB::ZLIB PkgConfig::ZSTD)

voxstore_test(raw_source_test raw_source_test.cc voxstore_storage voxstore_sources_test_util)
voxstore_test(nrrd_source_test nrrd_source_test.cc voxstore_storage voxstore_sources_test_util)
