# An independent reflection client (grpc-go's grpc_reflection_v1alpha from Debian's
# golang-google-grpc-dev, built offline at test time) lists the server's services and
# resolves every service, method and file (tests/reflection/run.sh).
find_program(EVASION_GO go)
if(NOT EVASION_GO OR
   NOT EXISTS /usr/share/gocode/src/google.golang.org/grpc/reflection/grpc_reflection_v1alpha)
  message(WARNING "tests/reflection: go or golang-google-grpc-dev is missing "
                  "(scripts/deps.sh installs both); reflection test not registered")
  return()
endif()
add_test(NAME reflection_resolves_every_service
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:evasion-server>
    ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(reflection_resolves_every_service PROPERTIES TIMEOUT 600 LABELS e2e)
