# firmware_api: the C ABI a controller embeds. firmware_api -> planner, hal.
handplan_core_library(firmware_api DEPENDS handplan::planner handplan::hal)
target_compile_definitions(firmware_api PRIVATE HANDPLAN_VERSION_STRING="${PROJECT_VERSION}")

# The same API built with the default planner only (PMD-Connect): its context
# holds no FIND PATH roadmap, which is what lets the image fit a 512 KiB part
# (docs/FIRMWARE.md, "The image on a microcontroller"). Same sources and
# headers; handplan_planner_built() tells the two apart at run time.
get_target_property(_hp_fw_sources firmware_api SOURCES)
add_library(firmware_api_connect_only STATIC ${_hp_fw_sources})
add_library(handplan::firmware_api_connect_only ALIAS firmware_api_connect_only)
target_include_directories(firmware_api_connect_only PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(firmware_api_connect_only PUBLIC cxx_std_17)
target_link_libraries(firmware_api_connect_only PUBLIC handplan::planner handplan::hal)
target_compile_definitions(firmware_api_connect_only PRIVATE HANDPLAN_VERSION_STRING="${PROJECT_VERSION}"
  HANDPLAN_FIRMWARE_FIND_PATH=0)
handplan_strict_warnings(firmware_api_connect_only)
target_compile_options(firmware_api_connect_only PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
set_target_properties(firmware_api_connect_only PROPERTIES OUTPUT_NAME handplan_firmware_api_connect_only
  EXPORT_NAME firmware_api_connect_only)
install(TARGETS firmware_api_connect_only EXPORT handplanTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
