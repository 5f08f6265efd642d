# voxstore_tools: the subcommands; the voxstore binary is a thin main() over them.
voxstore_library(voxstore_tools
  command.cc
  commands.cc
  terminal_progress.cc
)
target_link_libraries(voxstore_tools PUBLIC voxstore_storage Boost::program_options
  PRIVATE nlohmann_json::nlohmann_json)

add_executable(voxstore main.cc)
target_link_libraries(voxstore PRIVATE voxstore_tools)
