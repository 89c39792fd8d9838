# libFuzzer targets (EVASION_FUZZ=ON, clang 14 with libclang-rt-14-dev; scripts/fuzz.sh)
# and, in every build with tests, a replay of each target's corpus and regressions under
# ctest (fuzz_replay_*), so that a crash once found stays fixed.
set(EVASION_FUZZ_TARGETS json_request proto_request http_request)
foreach(t IN LISTS EVASION_FUZZ_TARGETS)
  if(t STREQUAL "http_request")
    set(libs evasion_server_lib)
  else()
    set(libs evasion_api)
  endif()
  if(EVASION_FUZZ)
    add_executable(fuzz_${t} ${t}_fuzzer.cc)
    target_link_libraries(fuzz_${t} PRIVATE ${libs} evasion_warnings)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endif()
  if(EVASION_BUILD_TESTS)
    add_executable(fuzz_replay_${t} ${t}_fuzzer.cc replay_main.cc)
    target_link_libraries(fuzz_replay_${t} PRIVATE ${libs} evasion_warnings)
    set_target_properties(fuzz_replay_${t} PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    add_test(NAME fuzz_replay_${t}
      COMMAND fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}
        ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
    set_tests_properties(fuzz_replay_${t} PROPERTIES TIMEOUT 120 LABELS fuzz)
  endif()
endforeach()
