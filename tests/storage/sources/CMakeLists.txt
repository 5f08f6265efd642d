# Tests of storage/sources: voxstore_test(name file.cc voxstore_storage).
add_library(voxstore_sources_test_util STATIC source_test_util.cc)
target_link_libraries(voxstore_sources_test_util PUBLIC voxstore_test_support GTest::gtest
  PRIVATE ZLIB::ZLIB PkgConfig::ZSTD)

voxstore_test(borrowed_source_test borrowed_source_test.cc voxstore_storage)
voxstore_test(raw_source_test raw_source_test.cc voxstore_storage voxstore_sources_test_util)
voxstore_test(nrrd_source_test nrrd_source_test.cc voxstore_storage voxstore_sources_test_util)
voxstore_test(metaimage_source_test metaimage_source_test.cc voxstore_storage voxstore_sources_test_util)
voxstore_test(slice_stack_source_test slice_stack_source_test.cc voxstore_storage voxstore_sources_test_util)
voxstore_test(time_series_test time_series_test.cc voxstore_storage)
voxstore_test(data_stream_test data_stream_test.cc voxstore_storage voxstore_sources_test_util)
voxstore_test(shared_data_test shared_data_test.cc voxstore_storage voxstore_test_support LABELS shared_data)

# The independent writers of the optional formats: Python scripts beside these tests.
add_library(voxstore_python_writer STATIC python_writer.cc)
target_link_libraries(voxstore_python_writer PUBLIC voxstore_test_support GTest::gtest)
target_compile_definitions(voxstore_python_writer PRIVATE VOXSTORE_SOURCES_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

if(VOXSTORE_HAVE_NIFTI)
  voxstore_test(nifti_source_test nifti_source_test.cc voxstore_storage voxstore_sources_test_util
    voxstore_python_writer LABELS slow)
endif()
if(VOXSTORE_HAVE_HDF5)
  voxstore_test(hdf5_source_test hdf5_source_test.cc voxstore_storage voxstore_sources_test_util
    voxstore_python_writer LABELS slow)
endif()
if(VOXSTORE_HAVE_TIFF)
  voxstore_test(tiff_source_test tiff_source_test.cc voxstore_storage voxstore_sources_test_util
    voxstore_python_writer LABELS slow)
endif()
if(VOXSTORE_HAVE_GDCM)
  voxstore_test(dicom_series_source_test dicom_series_source_test.cc voxstore_storage voxstore_sources_test_util
    voxstore_python_writer LABELS slow)
endif()
