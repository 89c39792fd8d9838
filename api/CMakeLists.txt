# evasion_json_writer: JsonObject and JsonQuote alone (api/json/object_writer.h), for the
# logger and the HTTP error bodies.
add_library(evasion_json_writer json/object_writer.cc)
target_include_directories(evasion_json_writer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evasion_json_writer PUBLIC absl::strings PRIVATE absl::str_format evasion_warnings)

# evasion_api: the one binding between the schema and the core (proto <-> core types,
# strict JSON, the service's Limits, the handlers), used by both the CLI (in-process) and
# the server.
add_library(evasion_api
  convert.cc
  handlers.cc
  handlers_bound.cc
  admission.cc
  batch_json.cc
  budget.cc
  handlers_plan.cc
  json.cc
  json/double_format.cc
  json/field_tables.cc
  json/printer.cc
  json/reader.cc
  limits.cc
  shorten.cc
  wire.cc)
target_include_directories(evasion_api PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evasion_api PUBLIC evasion_proto evasion_core evasion_json_writer PRIVATE absl::str_format evasion_warnings)

if(EVASION_BUILD_TESTS)
  evasion_test(api_convert_test convert_test.cc evasion_api)
  evasion_test(api_handlers_test handlers_test.cc evasion_api)
  evasion_test(api_bound_test handlers_bound_test.cc evasion_api)
  evasion_test(api_plan_test handlers_plan_test.cc evasion_api)
  evasion_test(api_json_reader_test json/reader_test.cc evasion_api)
  evasion_test(api_json_printer_test json/printer_test.cc evasion_api)
  evasion_test(api_json_field_tables_test json/field_tables_test.cc evasion_api)
  evasion_test(api_json_double_format_test json/double_format_test.cc evasion_api)
  evasion_test(api_json_object_writer_test json/object_writer_test.cc evasion_json_writer)
  evasion_test(api_robustness_test robustness_test.cc evasion_api)
  evasion_test(api_budget_test budget_test.cc evasion_api)
  evasion_test(api_admission_test admission_test.cc evasion_api)
  evasion_test(api_wire_test wire_test.cc evasion_api)
  evasion_test(api_shorten_test shorten_test.cc evasion_api)
  evasion_test(api_batch_json_test batch_json_test.cc evasion_api)
endif()
