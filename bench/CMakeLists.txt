# Benchmarks (Google Benchmark micro-benchmarks and scripts); results in RESULTS.md.
add_executable(synth_bench synth_bench.cc)
target_link_libraries(synth_bench PRIVATE voxstore_storage)
add_executable(composite_bench composite_bench.cc)
target_link_libraries(composite_bench PRIVATE voxstore_render voxstore_cluster)
