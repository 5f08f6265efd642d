# Programs against an installed voxstore (examples/README.md): a project of its own, not part of the
# main build. The tests build it against `cmake --install` output (tests/install/).
cmake_minimum_required(VERSION 3.25)
project(voxstore_examples LANGUAGES CXX)

find_package(voxstore 0.1 REQUIRED)

add_executable(ingest_and_query ingest_and_query.cc)
target_link_libraries(ingest_and_query PRIVATE voxstore::voxstore)

add_executable(store_info store_info.cc)
target_link_libraries(store_info PRIVATE voxstore::voxstore_index)

add_executable(render_image render_image.cc)
target_link_libraries(render_image PRIVATE voxstore::voxstore)
