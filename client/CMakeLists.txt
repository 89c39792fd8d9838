# evasion CLI: the API handlers in-process, or the same requests over gRPC (--server).
# The CLI's pieces as a library so that tests can link them.
add_library(evasion_cli_lib STATIC
  backend.cc
  generate.cc
  path_cmd.cc
  render.cc
  render_experiments.cc
  render_figure.cc
  svg.cc
  table.cc
  util.cc)
target_include_directories(evasion_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(evasion_cli_lib
  PUBLIC evasion_api evasion_proto evasion_core evasion_third_party_proto CLI11::CLI11
    absl::status absl::statusor absl::strings absl::str_format
  PRIVATE evasion_warnings)

add_executable(evasion main.cc experiment_cmd.cc experiment_plan.cc)
target_link_libraries(evasion PRIVATE evasion_cli_lib evasion_warnings)
set_target_properties(evasion PROPERTIES OUTPUT_NAME evasion)

if(EVASION_BUILD_TESTS)
  evasion_test(cli_lib_test cli_lib_test.cc evasion_cli_lib)
endif()
