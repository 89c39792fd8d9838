# Translational and Euclidean minimum Hamiltonian paths (paper Sec. IV): Held-Karp, the
# EMHP heuristic, the TMHP lemma and the capture tour.
target_sources(evasion_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/emhp.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/emhp_construct.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/emhp_held_karp.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/emhp_search.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/tmhp.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/two_level_tour.cc)
target_include_directories(evasion_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)

if(EVASION_BUILD_TESTS)
  evasion_test(emhp_test ${CMAKE_CURRENT_SOURCE_DIR}/emhp_test.cc evasion_core)
  evasion_test(emhp_fixed_end_test ${CMAKE_CURRENT_SOURCE_DIR}/emhp_fixed_end_test.cc
    evasion_core)
  evasion_test(emhp_search_test ${CMAKE_CURRENT_SOURCE_DIR}/emhp_search_test.cc evasion_core)
  target_include_directories(emhp_search_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  evasion_test(two_level_tour_test ${CMAKE_CURRENT_SOURCE_DIR}/two_level_tour_test.cc
    evasion_core)
  target_include_directories(two_level_tour_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  evasion_test(tmhp_test ${CMAKE_CURRENT_SOURCE_DIR}/tmhp_test.cc evasion_core)
endif()
