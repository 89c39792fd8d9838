# The web playground (web/), embedded into evasion-server as bytes so that the binary
# serves it with no files beside it. The list is explicit (no file(GLOB)); a new file
# needs an entry here and, for a new extension, a content type in server/web_assets.cc.
# Defines EVASION_WEB_ASSETS_CC, the generated source to compile into the server.
set(EVASION_WEB_FILES index.html playground.css playground.js favicon.svg)

set(EVASION_WEB_ASSETS_CC ${CMAKE_BINARY_DIR}/generated/web/web_assets_data.cc)
set(_evasion_web_deps ${PROJECT_SOURCE_DIR}/web/embed.cmake ${PROJECT_SOURCE_DIR}/cmake/hex_array.cmake)
foreach(_f IN LISTS EVASION_WEB_FILES)
  list(APPEND _evasion_web_deps ${PROJECT_SOURCE_DIR}/web/${_f})
endforeach()
string(REPLACE ";" "," _evasion_web_files_csv "${EVASION_WEB_FILES}")
add_custom_command(
  OUTPUT ${EVASION_WEB_ASSETS_CC}
  COMMAND ${CMAKE_COMMAND} -DWEB_DIR=${PROJECT_SOURCE_DIR}/web
    -DFILES=${_evasion_web_files_csv} -DOUT=${EVASION_WEB_ASSETS_CC}
    -P ${PROJECT_SOURCE_DIR}/web/embed.cmake
  DEPENDS ${_evasion_web_deps}
  COMMENT "Embedding web/ (${_evasion_web_files_csv}) into evasion-server"
  VERBATIM)
