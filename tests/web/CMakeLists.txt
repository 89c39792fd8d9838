# The web playground (web/, served by evasion-server at GET /). The embedded bytes are
# checked in-process by server/web_assets_test.cc. e2e_web_serving: the same through the real
# server's HTTP port, and the API's 404/405 answers kept. e2e_web_playground: the page in
# Debian's headless Chromium (selenium + chromedriver) against the real server; exit code 77
# (ctest: skipped) only when Chromium cannot start on the machine.
if(NOT EVASION_SYSTEM_PYTHON3)
  message(WARNING "tests/web: /usr/bin/python3 not found; browser test not registered")
  return()
endif()
evasion_python_test(e2e_web_serving ${CMAKE_CURRENT_SOURCE_DIR}/serving_test.py TIMEOUT 120)
evasion_python_test(e2e_web_playground ${CMAKE_CURRENT_SOURCE_DIR}/playground_test.py
  ENV "EVASION_CLI=$<TARGET_FILE:evasion>" "EVASION_WEB_OUT=${CMAKE_BINARY_DIR}/tests/web"
  SKIP_RETURN_CODE 77 RUN_SERIAL)
