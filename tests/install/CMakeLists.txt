# The installed CMake package works: install this build into a scratch prefix,
# then configure, build and run a tiny consumer with find_package(handplan).
set(_prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)
add_test(NAME install.package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DPREFIX=${_prefix}
    -DCONSUMER_SRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DCONSUMER_BUILD=${CMAKE_CURRENT_BINARY_DIR}/consumer-build
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(install.package_consumer PROPERTIES LABELS "install" RUN_SERIAL TRUE)
