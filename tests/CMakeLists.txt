# Cross-cutting and end-to-end tests; each owner adds a subdirectory.
add_subdirectory(cli)
add_subdirectory(server)
add_subdirectory(e2e)
add_subdirectory(reflection)
add_subdirectory(node)

# The repository names no package-archive host (deploy/make-base-image.sh reads apt's).
add_test(NAME repo_names_no_archive_host
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_no_archive_hosts.sh ${PROJECT_SOURCE_DIR})
add_subdirectory(web)
