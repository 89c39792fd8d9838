# Cross-cutting and end-to-end tests; each owner adds a subdirectory.
add_subdirectory(cli)
add_subdirectory(server)
add_subdirectory(e2e)
add_subdirectory(reflection)
add_subdirectory(web)
