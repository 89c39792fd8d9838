# The fundamental limit (paper Sec. IV, Theorem "upper bound"): the bound's terms, n_max*,
# the true argmax and the curve.
target_sources(evasion_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/upper_bound.cc)

if(EVASION_BUILD_TESTS)
  evasion_test(upper_bound_test ${CMAKE_CURRENT_SOURCE_DIR}/upper_bound_test.cc evasion_core)
endif()
