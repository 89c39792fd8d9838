# The paper's Monte Carlo experiments (Sec. V and the Sec. IV bound): seeded trial runners
# and their summaries. Plotting and CSV output live in the CLI.
target_sources(evasion_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/experiments.cc)

if(EVASION_BUILD_TESTS)
  evasion_test(experiments_test ${CMAKE_CURRENT_SOURCE_DIR}/experiments_test.cc evasion_core)
  # Time-varying (history-dependent) speeds against constant ones (docs/model.md).
  evasion_test(history_speeds_test ${CMAKE_CURRENT_SOURCE_DIR}/history_speeds_test.cc
    evasion_core)
endif()
