# In-process tests of evasion-server (owned by the server engineer).
evasion_test(status_mapping_test status_mapping_test.cc evasion_server_lib)
evasion_test(interrupt_test interrupt_test.cc evasion_server_lib)
evasion_test(grpc_server_test grpc_server_test.cc evasion_server_lib)
evasion_test(http_server_test http_server_test.cc evasion_server_lib OpenSSL::SSL)
evasion_test(options_test options_test.cc evasion_server_lib)
evasion_test(auth_test auth_test.cc evasion_server_lib)
evasion_test(http_security_test http_security_test.cc evasion_server_lib OpenSSL::SSL)
