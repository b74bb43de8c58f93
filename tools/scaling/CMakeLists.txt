# The scaling study (docs/SCENARIOS.md): planning time and collision checks vs
# the number of obstacles and vs the arm, as CSV and an SVG plot. The study and
# the plot are a library (the tests call the plot writer), the program a thin main.
add_library(handplan_scaling STATIC scaling_study.cpp svg_plot.cpp)
target_include_directories(handplan_scaling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(handplan_scaling PUBLIC handplan_scenes handplan_plot)
handplan_strict_warnings(handplan_scaling)

add_executable(handplan-scaling scaling_main.cpp)
target_link_libraries(handplan-scaling PRIVATE handplan_scaling CLI11::CLI11)
target_compile_definitions(handplan-scaling PRIVATE HANDPLAN_SCALING_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
handplan_strict_warnings(handplan-scaling)
