# End-to-end tests of the built `evasion` binary (exit codes, one-line errors, generate,
# render, table) and, when evasion-server is built, in-process vs --server equality.
set(EVASION_SERVER_BIN "")
if(TARGET evasion-server)
  set(EVASION_SERVER_BIN $<TARGET_FILE:evasion-server>)
endif()
evasion_test(cli_e2e_test cli_e2e_test.cc evasion_api)
target_compile_definitions(cli_e2e_test PRIVATE
  EVASION_CLI_BIN="$<TARGET_FILE:evasion>"
  EVASION_SERVER_BIN="${EVASION_SERVER_BIN}"
  EVASION_PYTHON="/usr/bin/python3")
add_dependencies(cli_e2e_test evasion)
if(TARGET evasion-server)
  add_dependencies(cli_e2e_test evasion-server)
endif()

# Sharded experiments (`--shard I/N` + `experiment merge`) equal the unsharded run.
add_test(NAME cli_experiment_shard
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/experiment_shard_test.sh $<TARGET_FILE:evasion>)
set_tests_properties(cli_experiment_shard PROPERTIES TIMEOUT 300)
# `evasion path` against the real binary.
evasion_test(path_e2e_test path_e2e_test.cc protobuf::libprotobuf)
target_compile_definitions(path_e2e_test PRIVATE EVASION_CLI_BIN="$<TARGET_FILE:evasion>")
target_include_directories(path_e2e_test PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(path_e2e_test evasion)
# `experiment sims|upperbound`: every model parameter is a flag and a CSV column.
evasion_test(experiment_params_test experiment_params_test.cc absl::strings)
target_compile_definitions(experiment_params_test PRIVATE EVASION_CLI_BIN="$<TARGET_FILE:evasion>")
target_include_directories(experiment_params_test PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(experiment_params_test evasion)
# docs/figures/ and the numbers the docs quote are what the code makes (scripts/figures.sh;
# --quick regenerates a deterministic subset of the rows: docs/experiments.md, "Regenerating").
add_test(NAME docs_figures
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/figures.sh --check --quick
          --evasion $<TARGET_FILE:evasion> --closed-form-test $<TARGET_FILE:closed_form_test>)
set_tests_properties(docs_figures PROPERTIES TIMEOUT 120)
# ... and that check fails, naming file, row and column, when a figure or quoted number
# drifts (on copies of docs/; a timing column may change).
add_test(NAME docs_figures_drift
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/figures_drift_test.sh ${PROJECT_SOURCE_DIR}
          $<TARGET_FILE:evasion> $<TARGET_FILE:closed_form_test>)
set_tests_properties(docs_figures_drift PROPERTIES TIMEOUT 120)
