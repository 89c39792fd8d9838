# Fundamental limit (paper Sec. IV) and experiments (Sec. V): EMHP/TMHP tours, Held-Karp,
# the capture tour, the upper-bound theorem and the Monte Carlo experiments.
target_sources(evasion_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/emhp.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/emhp_construct.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/emhp_held_karp.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/emhp_search.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/tmhp.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/upper_bound.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/experiments.cc)
target_include_directories(evasion_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)

if(EVASION_BUILD_TESTS)
  evasion_test(emhp_test ${CMAKE_CURRENT_SOURCE_DIR}/emhp_test.cc evasion_core)
  evasion_test(emhp_fixed_end_test ${CMAKE_CURRENT_SOURCE_DIR}/emhp_fixed_end_test.cc
    evasion_core)
  evasion_test(emhp_search_test ${CMAKE_CURRENT_SOURCE_DIR}/emhp_search_test.cc evasion_core)
  target_include_directories(emhp_search_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  evasion_test(tmhp_test ${CMAKE_CURRENT_SOURCE_DIR}/tmhp_test.cc evasion_core)
  evasion_test(upper_bound_test ${CMAKE_CURRENT_SOURCE_DIR}/upper_bound_test.cc evasion_core)
  evasion_test(experiments_test ${CMAKE_CURRENT_SOURCE_DIR}/experiments_test.cc evasion_core)
endif()

# The UpperBound/CaptureTour handlers' test lives beside handlers_bound.cc (proto/api/);
# registered here so that proto/CMakeLists.txt stays with its owner.
if(EVASION_BUILD_TESTS)
  evasion_test(api_bound_test ${PROJECT_SOURCE_DIR}/proto/api/handlers_bound_test.cc evasion_api)
endif()
target_link_libraries(evasion_core PRIVATE absl::str_format)
