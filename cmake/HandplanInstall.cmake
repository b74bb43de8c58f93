# `cmake --install` exports a CMake package: find_package(handplan) then link
# handplan::planner (and friends).
include(CMakePackageConfigHelpers)
install(EXPORT handplanTargets NAMESPACE handplan::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/handplan)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/handplanConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/handplanConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/handplan
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/handplanConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/handplanConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/handplanConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/handplan)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/config/robots ${CMAKE_CURRENT_SOURCE_DIR}/config/scenarios
        DESTINATION ${CMAKE_INSTALL_DATADIR}/handplan)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/handplan)
