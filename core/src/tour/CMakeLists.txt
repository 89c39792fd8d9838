# Translational and Euclidean minimum Hamiltonian paths (paper Sec. IV): Held-Karp, the
# EMHP heuristic, the TMHP lemma and the capture tour.
target_sources(evasion_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/emhp.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/tmhp.cc)
target_include_directories(evasion_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)

if(EVASION_BUILD_TESTS)
  evasion_test(emhp_test ${CMAKE_CURRENT_SOURCE_DIR}/emhp_test.cc evasion_core)
  evasion_test(tmhp_test ${CMAKE_CURRENT_SOURCE_DIR}/tmhp_test.cc evasion_core)
endif()
