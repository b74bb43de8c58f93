# The viewer (`handplan view`, docs/VIEWER.md): the page's data computed from
# the geometry API, the page written with three.js inlined. The page template
# and script (tools/viewer/) are built into the library.
set(HANDPLAN_THREE_DIR "${PROJECT_SOURCE_DIR}/tools/viewer/node_modules/three" CACHE PATH
    "The three npm package handplan view inlines (tools/setup.sh installs it; --three-dir overrides)")
set(_viewer_src ${PROJECT_SOURCE_DIR}/tools/viewer)
set(_assets_hpp ${CMAKE_CURRENT_BINARY_DIR}/generated/viewer_assets.hpp)
add_custom_command(OUTPUT ${_assets_hpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${_assets_hpp} -DHTML=${_viewer_src}/viewer.html -DJS=${_viewer_src}/viewer.js
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${_viewer_src}/viewer.html ${_viewer_src}/viewer.js ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the viewer's page and script")
add_library(handplan_view STATIC view_data.cpp view_page.cpp visual_meshes.cpp ${_assets_hpp})
target_include_directories(handplan_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(handplan_view PUBLIC handplan_io handplan_fitting handplan_planning)
target_compile_definitions(handplan_view PRIVATE HANDPLAN_VIEWER_THREE_DIR="${HANDPLAN_THREE_DIR}")
handplan_strict_warnings(handplan_view)
