# cmake -DIN=evasion.proto -DOUT=copy/evasion/v1/evasion.proto -P openapi_source.cmake
# Writes the copy of the schema that protoc-gen-swagger reads (proto/CMakeLists.txt): the
# same file with the proto3 `optional` label removed from field declarations, which that
# plugin does not support. Only lines that start with whitespace and `optional ` change.
file(READ "${IN}" text)
string(REGEX REPLACE "\n([ \t]+)optional " "\n\\1" text "${text}")
if(text MATCHES "\n[ \t]+optional ")
  message(FATAL_ERROR "openapi_source.cmake: an `optional` label is left in ${OUT}")
endif()
file(WRITE "${OUT}" "${text}")
