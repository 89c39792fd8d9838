# PlanCapture (the pursuers' side, docs/plan.md): the subset DP over Pareto frontiers with
# branch and bound (EXACT) and construction + local search scored by EXACT (HEURISTIC).
target_sources(evasion_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/plan.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/plan_exact.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/plan_heuristic.cc)

if(EVASION_BUILD_TESTS)
  evasion_test(plan_test ${CMAKE_CURRENT_SOURCE_DIR}/plan_test.cc evasion_core)
  target_include_directories(plan_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
endif()
