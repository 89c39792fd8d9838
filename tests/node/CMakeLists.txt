# e2e_node_client: Node's @grpc/proto-loader and @grpc/grpc-js (pinned in package-lock.json,
# `npm ci --offline` after one `npm ci`) load proto/evasion/v1/evasion.proto with only
# proto/ and proto/third_party/ as include folders and call the real server
# (node_client_test.py, client_test.mjs). Needs node, npm and Debian's /usr/bin/python3.
find_program(EVASION_NODE node)
find_program(EVASION_NPM npm)
if(NOT EVASION_NODE OR NOT EVASION_NPM OR NOT EVASION_SYSTEM_PYTHON3)
  message(WARNING "tests/node: node, npm or /usr/bin/python3 not found; e2e_node_client not registered")
  return()
endif()
evasion_python_test(e2e_node_client ${CMAKE_CURRENT_SOURCE_DIR}/node_client_test.py)
