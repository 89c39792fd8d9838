# evasion_hex_array(FILE BYTES_VAR SIZE_VAR): reads FILE and sets BYTES_VAR to its bytes as
# a C array initializer body ("0x.., " 16 to a line, then a trailing 0x00 so that an empty
# file stays legal C++) and SIZE_VAR to its length. Shared by the build-time embedders
# (web/embed.cmake, server/embed_openapi.cmake), which run in cmake -P script mode.
function(evasion_hex_array file bytes_var size_var)
  file(READ "${file}" hex HEX)
  string(LENGTH "${hex}" hex_length)
  math(EXPR size "${hex_length} / 2")
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
  string(REPEAT "0x..," 16 line)
  string(REGEX REPLACE "(${line})" "\\1\n    " bytes "${bytes}")
  set(${bytes_var} "${bytes}0x00" PARENT_SCOPE)
  set(${size_var} "${size}" PARENT_SCOPE)
endfunction()
