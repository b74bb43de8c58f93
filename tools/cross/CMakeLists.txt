# tools/cross: the host side of the cross builds (docs/CROSS.md).
#  handplan_embed_scenario  build-time generator: scenario + robot JSON -> C++
#                           that fills the core's structs (for firmware images)
#  handplan_result_diff     compares a firmware's printed result with the host's
#  handplan_libm_diff       compares the libm probe image's results with the host's libm
#  handplan_firmware_host   the firmware image's scenario and printing code built
#                           for this machine, so that the tools suite checks them
#                           against the JSON loaders and the CLI's result writer
add_executable(handplan_embed_scenario embed_scenario.cpp)
target_link_libraries(handplan_embed_scenario PRIVATE handplan_io CLI11::CLI11)
handplan_strict_warnings(handplan_embed_scenario)

add_executable(handplan_result_diff result_diff.cpp)
target_link_libraries(handplan_result_diff PRIVATE nlohmann_json::nlohmann_json CLI11::CLI11)
handplan_strict_warnings(handplan_result_diff)

set(_hp_board "${PROJECT_SOURCE_DIR}/firmware_api/boards/mps2_an500")

# The libm probe image's output against this machine's libm.
add_executable(handplan_libm_diff libm_diff.cpp)
target_include_directories(handplan_libm_diff PRIVATE "${_hp_board}")
handplan_strict_warnings(handplan_libm_diff)
set(_hp_gen_dir "${CMAKE_CURRENT_BINARY_DIR}/embedded")
set(_hp_scenario "${PROJECT_SOURCE_DIR}/config/scenarios/iros09-scenario1.json")
file(GLOB _hp_robot_files CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/config/robots/*.json")
# In a cross build the generator is a target program: it runs through the
# emulator, like the tests.
add_custom_command(
  OUTPUT "${_hp_gen_dir}/embedded_scenario.hpp" "${_hp_gen_dir}/embedded_scenario.cpp"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${_hp_gen_dir}"
  COMMAND ${CMAKE_CROSSCOMPILING_EMULATOR} "$<TARGET_FILE:handplan_embed_scenario>" "${_hp_scenario}"
          --out-dir "${_hp_gen_dir}"
  DEPENDS handplan_embed_scenario "${_hp_scenario}" ${_hp_robot_files}
  COMMENT "Generating the embedded scenario (host check of the firmware's)"
  VERBATIM)
add_library(handplan_firmware_host STATIC
  "${_hp_gen_dir}/embedded_scenario.cpp"
  "${_hp_board}/decimal.cpp" "${_hp_board}/json_writer.cpp" "${_hp_board}/plan_json.cpp"
  "${_hp_board}/image_app.cpp" "${_hp_board}/mock_devices.cpp")
target_include_directories(handplan_firmware_host PUBLIC "${_hp_gen_dir}" "${_hp_board}")
target_link_libraries(handplan_firmware_host PUBLIC handplan::firmware_api handplan::sim handplan::planner)
target_compile_definitions(handplan_firmware_host PUBLIC
  HANDPLAN_EMBEDDED_SCENARIO_FILE="${_hp_scenario}")
handplan_strict_warnings(handplan_firmware_host)
