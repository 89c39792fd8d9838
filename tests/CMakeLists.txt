# Cross-cutting and end-to-end tests against the real binaries; each owner adds a
# subdirectory. Unit tests live beside their code (core/, api/, client/, server/).

# The Python end-to-end tests (e2e/, node/, web/) run with Debian's /usr/bin/python3
# (python3-grpcio; the python3 on PATH may be another interpreter), EVASION_SYSTEM_PYTHON3,
# against the built server, named in their environment with the schema's folder:
#   evasion_python_test(NAME SCRIPT [ARGS args...] [TIMEOUT s (300)] [LABELS l... (e2e)]
#                       [ENV VAR=value...] [SKIP_RETURN_CODE code] [RUN_SERIAL])
find_program(EVASION_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
function(evasion_python_test name script)
  cmake_parse_arguments(PARSE_ARGV 2 arg "RUN_SERIAL" "TIMEOUT;SKIP_RETURN_CODE"
    "ARGS;LABELS;ENV")
  add_test(NAME ${name} COMMAND ${EVASION_SYSTEM_PYTHON3} ${script} ${arg_ARGS})
  set(env "EVASION_SERVER=$<TARGET_FILE:evasion-server>"
    "EVASION_PROTO_DIR=${PROJECT_SOURCE_DIR}/proto" ${arg_ENV} PYTHONDONTWRITEBYTECODE=1)
  if(NOT arg_TIMEOUT)
    set(arg_TIMEOUT 300)
  endif()
  if(NOT arg_LABELS)
    set(arg_LABELS e2e)
  endif()
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${env}" TIMEOUT ${arg_TIMEOUT}
    LABELS "${arg_LABELS}")
  if(arg_RUN_SERIAL)
    set_tests_properties(${name} PROPERTIES RUN_SERIAL TRUE)
  endif()
  if(arg_SKIP_RETURN_CODE)
    set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE ${arg_SKIP_RETURN_CODE})
  endif()
endfunction()

add_subdirectory(cli)
add_subdirectory(e2e)
add_subdirectory(reflection)
add_subdirectory(node)

# The repository names no package-archive host (deploy/make-base-image.sh reads apt's).
add_test(NAME repo_names_no_archive_host
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_no_archive_hosts.sh ${PROJECT_SOURCE_DIR})
# Every C++, proto, Python and shell source of ours carries the SPDX licence line.
add_test(NAME repo_spdx_lines COMMAND ${PROJECT_SOURCE_DIR}/scripts/spdx.py --check)
# No source file outside the tests over 800 lines, no function over 150 (issue 22); the
# scanner's own cases first.
add_test(NAME repo_house_limits_scanner
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/house_limits.py --self-test)
add_test(NAME repo_house_limits COMMAND ${PROJECT_SOURCE_DIR}/scripts/house_limits.py)
add_subdirectory(web)
