# cmake -DCOMMITTED=docs/openapi.json -DGENERATED=build/.../evasion.swagger.json -P ...
# The test openapi_committed: the committed description must be the generated one, byte
# for byte, so docs/openapi.json cannot go stale when evasion.proto changes.
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${COMMITTED}" "${GENERATED}"
  RESULT_VARIABLE differs)
if(differs)
  message(FATAL_ERROR "${COMMITTED} differs from the description generated from "
    "evasion.proto (${GENERATED}); refresh it with "
    "`cmake --build build --target update-openapi` and commit it")
endif()
message(STATUS "${COMMITTED} is the generated description")
