# The HTML report: a template, its script and style, three.js (Debian's libjs-three) inlined,
# and the code that fills them with one run's data.
find_file(ARCHIMEDES_THREE_JS three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH
          DOC "three.js (Debian package libjs-three)")
find_file(ARCHIMEDES_ORBIT_CONTROLS_JS OrbitControls.js
          PATHS /usr/share/javascript/three/examples/js/controls NO_DEFAULT_PATH
          DOC "three.js OrbitControls (Debian package libjs-three)")
if(NOT ARCHIMEDES_THREE_JS OR NOT ARCHIMEDES_ORBIT_CONTROLS_JS)
  message(FATAL_ERROR "three.js not found: install Debian's libjs-three (scripts/setup does)")
endif()

set(ASSET_NAMES ThreeJs OrbitControlsJs ReportHtml ReportCss ReportJs BatchHtml BatchJs FamilyHtml
                FamilyJs PagesCss PagesJs)
set(ASSET_FILES ${ARCHIMEDES_THREE_JS} ${ARCHIMEDES_ORBIT_CONTROLS_JS}
                ${CMAKE_CURRENT_SOURCE_DIR}/template/report.html
                ${CMAKE_CURRENT_SOURCE_DIR}/template/report.css
                ${CMAKE_CURRENT_SOURCE_DIR}/template/report.js
                ${CMAKE_CURRENT_SOURCE_DIR}/template/batch.html
                ${CMAKE_CURRENT_SOURCE_DIR}/template/batch.js
                ${CMAKE_CURRENT_SOURCE_DIR}/template/family.html
                ${CMAKE_CURRENT_SOURCE_DIR}/template/family.js
                ${CMAKE_CURRENT_SOURCE_DIR}/template/pages.css
                ${CMAKE_CURRENT_SOURCE_DIR}/template/pages.js)
set(ASSETS_CC ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cc)
add_custom_command(
  OUTPUT ${ASSETS_CC}
  COMMAND ${CMAKE_COMMAND} -DOUT=${ASSETS_CC} "-DNAMES=${ASSET_NAMES}" "-DFILES=${ASSET_FILES}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_assets.cmake
  DEPENDS ${ASSET_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_assets.cmake
  COMMENT "Embedding the report's assets"
  VERBATIM)

add_library(archimedes_reports STATIC src/report.cc src/batch_report.cc src/family_report.cc src/display_mesh.cc
                                      src/template_fill.cc ${ASSETS_CC})
add_library(archimedes::reports ALIAS archimedes_reports)
target_include_directories(archimedes_reports PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                              PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(archimedes_reports PUBLIC archimedes::planning archimedes::outputs archimedes::inference archimedes::model
                                         PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
archimedes_target_defaults(archimedes_reports)
