# Compile-time capacities and core-wide definitions (header only).
add_library(config INTERFACE)
add_library(handplan::config ALIAS config)
target_include_directories(config INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(config INTERFACE cxx_std_17)
# The capacity profile is part of every core type's layout: all of the core
# and whatever uses it must see the same one, so it travels with the target.
if(HANDPLAN_MCU_PROFILE)
  target_compile_definitions(config INTERFACE HANDPLAN_MCU_PROFILE=1)
endif()
set_target_properties(config PROPERTIES EXPORT_NAME config)
install(TARGETS config EXPORT handplanTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
