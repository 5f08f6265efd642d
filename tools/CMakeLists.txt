# voxstore_tools: the subcommands; the voxstore binary is a thin main() over them.
voxstore_library(voxstore_tools
  bench_balance_command.cc
  bench_command.cc
  bench_io_command.cc
  bench_query_command.cc
  bench_render_command.cc
  cli_values.cc
  command.cc
  commands.cc
  demo_command.cc
  extract_command.cc
  format.cc
  info_json.cc
  info_command.cc
  ingest_command.cc
  query_image.cc
  query_report.cc
  render_command.cc
  render_volume.cc
  query_command.cc
  raw_volume_output.cc
  series_ingest.cc
  source_options.cc
  synth_command.cc
  terminal_progress.cc
)
target_link_libraries(voxstore_tools PUBLIC voxstore_query voxstore_render voxstore_index voxstore_storage Boost::program_options
  PRIVATE nlohmann_json::nlohmann_json)
add_subdirectory(cluster)
add_subdirectory(serve)
# No VOXSTORE_WITH_MPI macro here: tools/ asks BuiltWithMpi() (tools/cluster/mpi_world.h), so
# switching the option rebuilds tools/cluster/ and the tests that ask, not every subcommand.
target_link_libraries(voxstore_tools PUBLIC voxstore_cluster)

add_executable(voxstore main.cc)
target_link_libraries(voxstore PRIVATE voxstore_tools)
