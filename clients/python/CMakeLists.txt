# The Python package's tests (clients/python/README.md, "Tests"). They need Debian's
# /usr/bin/python3 with python3-grpcio, python3-protobuf, python3-pytest, python3-numpy,
# python3-matplotlib and python3-venv (scripts/deps.sh), protoc (the drift check) and
# openssl (the TLS cases).
find_program(EVASION_PYCLIENT_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT EVASION_PYCLIENT_PYTHON3)
  message(WARNING "clients/python: /usr/bin/python3 not found; pyclient tests not registered")
  return()
endif()
set(_pyclient_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(_pyclient_env
  "EVASION_SERVER=$<TARGET_FILE:evasion-server>;EVASION_CLI=$<TARGET_FILE:evasion>;EVASION_PROTO_DIR=${PROJECT_SOURCE_DIR}/proto;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")

# evasion_client/_proto/schema.binpb is what gen_protos.py makes from the schema today.
add_test(NAME pyclient_protos_committed
  COMMAND ${EVASION_PYCLIENT_PYTHON3} ${_pyclient_dir}/gen_protos.py --check)
set_tests_properties(pyclient_protos_committed PROPERTIES TIMEOUT 60 LABELS pyclient)

# The package from the source tree against the real server (pytest).
add_test(NAME pyclient
  COMMAND ${EVASION_PYCLIENT_PYTHON3} -m pytest -q -p no:cacheprovider -s
    ${_pyclient_dir}/tests/test_units.py ${_pyclient_dir}/tests/test_client.py
    ${_pyclient_dir}/tests/test_batch.py
    ${_pyclient_dir}/tests/test_example.py
  WORKING_DIRECTORY ${_pyclient_dir})
set_tests_properties(pyclient PROPERTIES
  ENVIRONMENT "${_pyclient_env};PYTHONPATH=${_pyclient_dir}"
  TIMEOUT 400
  LABELS "pyclient;e2e")

# The README's install command (venv + pip, offline) and every example of the README, run
# with the installed package.
add_test(NAME pyclient_install
  COMMAND ${EVASION_PYCLIENT_PYTHON3} -m pytest -q -p no:cacheprovider
    ${_pyclient_dir}/tests/test_install.py
  WORKING_DIRECTORY ${_pyclient_dir})
set_tests_properties(pyclient_install PROPERTIES
  ENVIRONMENT "${_pyclient_env}"
  TIMEOUT 300
  LABELS "pyclient;e2e")
