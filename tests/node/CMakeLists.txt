# e2e_node_client: Node's @grpc/proto-loader and @grpc/grpc-js (pinned in package-lock.json,
# `npm ci --offline` after one `npm ci`) load proto/evasion/v1/evasion.proto with only
# proto/ and proto/third_party/ as include folders and call the real server
# (node_client_test.py, client_test.mjs). Needs node, npm and Debian's /usr/bin/python3.
find_program(EVASION_NODE node)
find_program(EVASION_NPM npm)
find_program(EVASION_NODE_TEST_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT EVASION_NODE OR NOT EVASION_NPM OR NOT EVASION_NODE_TEST_PYTHON3)
  message(WARNING "tests/node: node, npm or /usr/bin/python3 not found; e2e_node_client not registered")
  return()
endif()
add_test(NAME e2e_node_client
  COMMAND ${EVASION_NODE_TEST_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/node_client_test.py)
set_tests_properties(e2e_node_client PROPERTIES
  ENVIRONMENT "EVASION_SERVER=$<TARGET_FILE:evasion-server>;EVASION_PROTO_DIR=${PROJECT_SOURCE_DIR}/proto;PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 300
  LABELS e2e)
