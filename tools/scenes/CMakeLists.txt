# Harder scenes (docs/SCENARIOS.md): the clutter and detour generators as a
# library (used by make_clutter, make_detour, the scaling study and the
# tests) and their tools.
add_library(handplan_scenes STATIC clutter.cpp detour.cpp scene_checks.cpp)
target_include_directories(handplan_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(handplan_scenes PUBLIC handplan_io handplan_planning)
handplan_strict_warnings(handplan_scenes)

if(HANDPLAN_BUILD_DEV_TOOLS)
  foreach(_name make_clutter make_detour scene_check retarget_scene find_slot robot_self_survey)
    add_executable(${_name} ${_name}.cpp)
    target_link_libraries(${_name} PRIVATE handplan_scenes CLI11::CLI11)
    handplan_strict_warnings(${_name})
  endforeach()
endif()
