# Tests of tools/cluster/: a small MPI program run under the real mpirun.
add_executable(mpi_world_driver mpi_world_driver.cc)
target_link_libraries(mpi_world_driver PRIVATE voxstore_cluster voxstore_render)
voxstore_test(mpi_world_test mpi_world_test.cc voxstore_storage)
target_compile_definitions(mpi_world_test PRIVATE VOXSTORE_MPI_DRIVER="$<TARGET_FILE:mpi_world_driver>")
add_dependencies(mpi_world_test mpi_world_driver)
voxstore_test(query_image_test query_image_test.cc voxstore_tools)
voxstore_test(query_image_mpirun_test query_image_mpirun_test.cc voxstore_render)
add_dependencies(query_image_mpirun_test voxstore)
