# The importers (handplan import-urdf, import-moveit; docs/URDF.md): URDF and
# SRDF robots, MoveIt planning scenes. Host only and optional: built when
# Debian's liburdfdom-dev, libtinyxml2-dev and libyaml-cpp-dev are found; the
# handplan command then has the two subcommands.
# Off in cross builds (no host libraries there) and in the sanitizer build
# (its suites are the core's; the importers' libraries are not instrumented).
set(_hp_import_default ON)
if(CMAKE_CROSSCOMPILING OR HANDPLAN_SANITIZE)
  set(_hp_import_default OFF)
endif()
option(HANDPLAN_BUILD_IMPORT "Build the URDF and MoveIt importers when their libraries are found" ${_hp_import_default})
if(NOT HANDPLAN_BUILD_IMPORT)
  return()
endif()
find_package(urdfdom QUIET)
find_package(tinyxml2 QUIET)
find_package(yaml-cpp QUIET)
if(NOT urdfdom_FOUND OR NOT tinyxml2_FOUND OR NOT yaml-cpp_FOUND)
  message(STATUS "handplan import-urdf / import-moveit: liburdfdom-dev, libtinyxml2-dev or libyaml-cpp-dev not found, not built")
  return()
endif()
message(STATUS "handplan import-urdf / import-moveit: built")

add_library(handplan_import STATIC
  mesh_io.cpp srdf.cpp urdf_import.cpp moveit_import.cpp yaml_strict.cpp import_commands.cpp)
target_include_directories(handplan_import PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/../cli)
target_include_directories(handplan_import SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(handplan_import PUBLIC handplan_io handplan_fitting CLI11::CLI11 PRIVATE ${urdfdom_LIBRARIES} tinyxml2::tinyxml2 yaml-cpp)
target_compile_definitions(handplan_import PRIVATE HANDPLAN_IMPORT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
handplan_strict_warnings(handplan_import)
