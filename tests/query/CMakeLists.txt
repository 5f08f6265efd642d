# Tests of query/. One voxstore_test() per unit: voxstore_test(name file.cc libs...).
# Oracles shared by the suites: brute-force marching cubes, synthetic volumes, mesh checks.
add_library(voxstore_query_test_support STATIC mesh_checks.cc reference_marching_cubes.cc test_volumes.cc)
target_link_libraries(voxstore_query_test_support PUBLIC voxstore_query voxstore_test_support GTest::gtest)

voxstore_test(marching_cubes_test marching_cubes_test.cc voxstore_query)
voxstore_test(edge_map_test edge_map_test.cc voxstore_query)
voxstore_test(metacell_triangulator_test metacell_triangulator_test.cc voxstore_query_test_support)
voxstore_test(isosurface_test isosurface_test.cc voxstore_query_test_support)
voxstore_test(ply_writer_test ply_writer_test.cc voxstore_query_test_support)
voxstore_test(ply_reader_test ply_reader_test.cc voxstore_query)
voxstore_test(mesh_writer_test mesh_writer_test.cc voxstore_query)
voxstore_test(store_query_test store_query_test.cc voxstore_query_test_support)

# Counts against VTK's vtkFlyingEdges3D; skips itself when VOXSTORE_VTK_PYTHON cannot import vtk.
set(VOXSTORE_VTK_PYTHON "/usr/bin/python3" CACHE STRING "A Python that can import vtk (python3-vtk9)")
voxstore_test(vtk_flying_edges_test vtk_flying_edges_test.cc voxstore_query_test_support nlohmann_json::nlohmann_json)
target_compile_definitions(vtk_flying_edges_test PRIVATE
  VOXSTORE_VTK_PYTHON="${VOXSTORE_VTK_PYTHON}"
  VOXSTORE_VTK_SCRIPT="${PROJECT_SOURCE_DIR}/bench/vtk_flying_edges_check.py")
voxstore_test(isosurface_query_test isosurface_query_test.cc voxstore_query_test_support)
voxstore_test(shared_data_query_test shared_data_query_test.cc voxstore_query_test_support LABELS shared_data)
voxstore_test(distributed_query_test distributed_query_test.cc voxstore_query_test_support)
