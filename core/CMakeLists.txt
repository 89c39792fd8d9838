# evasion_core: pure C++20 mathematics of the paper; no RPC, JSON or logging.
add_library(evasion_core
  src/checks.cc
  src/field_error.cc
  src/model.cc
  src/strategy.cc
  src/exact.cc
  src/seq_grec.cc
  src/closed_form.cc)
target_include_directories(evasion_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(evasion_core
  PUBLIC absl::status absl::statusor absl::span absl::strings absl::cord
  PRIVATE Eigen3::Eigen absl::str_format evasion_warnings)

# Tours (Sec. IV), the upper bound (Sec. IV) and the experiments (Sec. V).
add_subdirectory(src/tour)
add_subdirectory(src/bound)
add_subdirectory(src/experiments)
add_subdirectory(src/plan)

if(EVASION_BUILD_TESTS)
  evasion_test(checks_test src/checks_test.cc evasion_core)
  evasion_test(model_test src/model_test.cc evasion_core)
  evasion_test(strategy_test src/strategy_test.cc evasion_core)
  evasion_test(exact_test src/exact_test.cc evasion_core)
  evasion_test(closed_form_test src/closed_form_test.cc evasion_core)
endif()
