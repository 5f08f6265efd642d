# Tests of tools/ (subcommands run in-process or as the built binary).
voxstore_test(command_test command_test.cc voxstore_tools)
voxstore_test(synth_command_test synth_command_test.cc voxstore_tools)
voxstore_test(bench_render_command_test bench_render_command_test.cc voxstore_tools)
voxstore_test(ingest_kill_test ingest_kill_test.cc voxstore_index LABELS slow)
voxstore_test(concurrent_ingest_test concurrent_ingest_test.cc voxstore_index LABELS slow)
add_dependencies(concurrent_ingest_test voxstore)
voxstore_test(ingest_command_test ingest_command_test.cc voxstore_tools)
voxstore_test(extract_command_test extract_command_test.cc voxstore_tools)
voxstore_test(concurrent_query_test concurrent_query_test.cc voxstore_storage)
add_subdirectory(cluster)
voxstore_test(mpi_query_test mpi_query_test.cc voxstore_query_test_support nlohmann_json::nlohmann_json)
target_compile_definitions(mpi_query_test PRIVATE VOXSTORE_WITH_MPI=$<BOOL:${VOXSTORE_WITH_MPI}>)
voxstore_test(demo_command_test demo_command_test.cc voxstore_query)
target_compile_definitions(demo_command_test PRIVATE VOXSTORE_WITH_MPI=$<BOOL:${VOXSTORE_WITH_MPI}>)
add_dependencies(demo_command_test voxstore)
voxstore_test(source_options_test source_options_test.cc voxstore_tools voxstore_sources_test_util
  voxstore_python_writer)
target_compile_definitions(source_options_test PRIVATE VOXSTORE_HAVE_HDF5=$<BOOL:${VOXSTORE_HAVE_HDF5}>)
# `query --out` as PLY, STL, OBJ and glb, read back by VTK's readers and numpy parsers (Python);
# ~7 s (slow); exit code 77 (no numpy) is a skip.
add_test(NAME mesh_formats_test
         COMMAND ${VOXSTORE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/mesh_formats_test.py $<TARGET_FILE:voxstore>
                 ${CMAKE_CURRENT_BINARY_DIR}/mesh_formats_test.work)
set_tests_properties(mesh_formats_test PROPERTIES LABELS "tools;slow" SKIP_RETURN_CODE 77)
voxstore_test(live_ingest_stress_test live_ingest_stress_test.cc nlohmann_json::nlohmann_json LABELS slow stress)
add_dependencies(live_ingest_stress_test voxstore)
voxstore_test(resource_limits_test resource_limits_test.cc LABELS slow)
add_dependencies(resource_limits_test voxstore)
voxstore_test(series_ingest_test series_ingest_test.cc voxstore_tools)
voxstore_test(series_ingest_kill_test series_ingest_kill_test.cc voxstore_index LABELS slow)
add_dependencies(series_ingest_kill_test voxstore)
# NIfTI and TIFF files written by nibabel and tifffile, ingested (4-D NIfTI as a time series) and
# extracted, against those libraries' own reading (Python; exit code 77 = a module is missing).
add_test(NAME nifti_tiff_ingest_test
         COMMAND ${VOXSTORE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/nifti_tiff_ingest_test.py $<TARGET_FILE:voxstore>
                 ${CMAKE_CURRENT_BINARY_DIR}/nifti_tiff_ingest_test.work)
set_tests_properties(nifti_tiff_ingest_test PROPERTIES LABELS "tools;slow" SKIP_RETURN_CODE 77)
# `info`'s world frame and rescale and `query --units world`, against nibabel's affine and the
# patient coordinates of a pydicom-written series (Python; exit code 77 = a module is missing).
add_test(NAME world_units_test
         COMMAND ${VOXSTORE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/world_units_test.py $<TARGET_FILE:voxstore>
                 ${CMAKE_CURRENT_BINARY_DIR}/world_units_test.work ${PROJECT_SOURCE_DIR}/tests/storage/sources)
set_tests_properties(world_units_test PROPERTIES LABELS tools SKIP_RETURN_CODE 77)
# Each reader streams: a 131 MB volume in every format ingested under a 32 MiB budget with the raw
# file's peak RSS (Python; ~50 s, slow; 77 = skipped: a module is missing or a sanitized build).
add_test(NAME reader_memory_test
         COMMAND ${VOXSTORE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/reader_memory_test.py $<TARGET_FILE:voxstore>
                 ${CMAKE_CURRENT_BINARY_DIR}/reader_memory_test.work ${PROJECT_SOURCE_DIR}/tests/storage/sources)
set_tests_properties(reader_memory_test PROPERTIES LABELS "tools;slow" SKIP_RETURN_CODE 77)
voxstore_test(info_command_test info_command_test.cc voxstore_tools nlohmann_json::nlohmann_json)
