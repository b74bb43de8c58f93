# Compile-time capacities and core-wide definitions (header only).
add_library(config INTERFACE)
add_library(handplan::config ALIAS config)
target_include_directories(config INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(config INTERFACE cxx_std_17)
set_target_properties(config PROPERTIES EXPORT_NAME config)
install(TARGETS config EXPORT handplanTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
