# Fundamental limit (paper Sec. IV) and experiments (Sec. V): EMHP/TMHP tours, Held-Karp,
# the capture tour, the upper-bound theorem and the Monte Carlo experiments.
target_sources(evasion_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/emhp.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/tmhp.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/upper_bound.cc)
target_include_directories(evasion_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)

if(EVASION_BUILD_TESTS)
  evasion_test(emhp_test ${CMAKE_CURRENT_SOURCE_DIR}/emhp_test.cc evasion_core)
  evasion_test(tmhp_test ${CMAKE_CURRENT_SOURCE_DIR}/tmhp_test.cc evasion_core)
  evasion_test(upper_bound_test ${CMAKE_CURRENT_SOURCE_DIR}/upper_bound_test.cc evasion_core)
endif()
