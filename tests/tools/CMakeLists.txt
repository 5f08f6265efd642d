# Tests of tools/ (subcommands run in-process or as the built binary).
voxstore_test(synth_command_test synth_command_test.cc voxstore_tools)
voxstore_test(ingest_kill_test ingest_kill_test.cc voxstore_index)
voxstore_test(concurrent_query_test concurrent_query_test.cc voxstore_storage)
add_subdirectory(cluster)
voxstore_test(mpi_query_test mpi_query_test.cc voxstore_query_test_support nlohmann_json::nlohmann_json)
target_compile_definitions(mpi_query_test PRIVATE VOXSTORE_WITH_MPI=$<BOOL:${VOXSTORE_WITH_MPI}>)
