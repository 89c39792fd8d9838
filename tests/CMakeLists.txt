# Cross-cutting and end-to-end tests against the real binaries; each owner adds a
# subdirectory. Unit tests live beside their code (core/, api/, client/, server/).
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
