# The web playground (web/, served by evasion-server at GET /). The embedded bytes are
# checked in-process by server/web_assets_test.cc. e2e_web_serving: the same through the real
# server's HTTP port, and the API's 404/405 answers kept. e2e_web_playground: the page in
# Debian's headless Chromium (selenium + chromedriver) against the real server; exit code 77
# (ctest: skipped) only when Chromium cannot start on the machine.
find_program(EVASION_WEB_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT EVASION_WEB_PYTHON3)
  message(WARNING "tests/web: /usr/bin/python3 not found; browser test not registered")
  return()
endif()
add_test(NAME e2e_web_serving
  COMMAND ${EVASION_WEB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/serving_test.py)
set_tests_properties(e2e_web_serving PROPERTIES
  ENVIRONMENT "EVASION_SERVER=$<TARGET_FILE:evasion-server>;PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 120
  LABELS e2e)
add_test(NAME e2e_web_playground
  COMMAND ${EVASION_WEB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/playground_test.py)
set_tests_properties(e2e_web_playground PROPERTIES
  ENVIRONMENT "EVASION_SERVER=$<TARGET_FILE:evasion-server>;EVASION_CLI=$<TARGET_FILE:evasion>;EVASION_WEB_OUT=${CMAKE_BINARY_DIR}/tests/web;PYTHONDONTWRITEBYTECODE=1"
  SKIP_RETURN_CODE 77
  TIMEOUT 300
  RUN_SERIAL TRUE
  LABELS e2e)
