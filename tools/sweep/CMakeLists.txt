# The large random sweep (docs/FUZZING.md): a library (a test runs a few
# queries of it) and handplan-sweep, which CI runs under ASan + UBSan.
add_library(handplan_sweep STATIC sweep.cpp)
target_include_directories(handplan_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(handplan_sweep PUBLIC handplan_io handplan_planning)
handplan_strict_warnings(handplan_sweep)

add_executable(handplan-sweep sweep_main.cpp)
target_link_libraries(handplan-sweep PRIVATE handplan_sweep handplan_options CLI11::CLI11)
target_compile_definitions(handplan-sweep PRIVATE HANDPLAN_SWEEP_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
handplan_strict_warnings(handplan-sweep)
