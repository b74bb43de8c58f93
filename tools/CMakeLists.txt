# Host tools: JSON loading (nlohmann-json) into the core's plain structs, the
# handplan CLI (CLI11), fitting tools, benchmarks. Host only; may allocate/throw.
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# handplan_io: the file formats (robot, scenario, result, limits, PMD, planner
# parameters; docs/FORMATS.md) <-> core structs.
file(GLOB _io_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
add_library(handplan_io STATIC ${_io_srcs})
target_include_directories(handplan_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/io)
target_link_libraries(handplan_io PUBLIC handplan::planner handplan::hal nlohmann_json::nlohmann_json)
target_compile_definitions(handplan_io PRIVATE
  HANDPLAN_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  HANDPLAN_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/handplan")
handplan_strict_warnings(handplan_io)

# handplan_fitting: collision hulls fitted to meshes, the PMD model fitted to
# glove data (tools/fitting/; the programs that run them are in tools/fit/).
add_library(handplan_fitting STATIC ${CMAKE_CURRENT_SOURCE_DIR}/fitting/mesh_fit.cpp
                                    ${CMAKE_CURRENT_SOURCE_DIR}/fitting/pmd_fit.cpp)
target_include_directories(handplan_fitting PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/fitting)
target_link_libraries(handplan_fitting PUBLIC handplan_io)
handplan_strict_warnings(handplan_fitting)

# handplan_planning: the planners run on a loaded scenario, and the validator
# that checks a path against the scene (tools/planning/).
add_library(handplan_planning STATIC ${CMAKE_CURRENT_SOURCE_DIR}/planning/run_planner.cpp
                                     ${CMAKE_CURRENT_SOURCE_DIR}/planning/validate_path.cpp)
target_include_directories(handplan_planning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/planning)
target_link_libraries(handplan_planning PUBLIC handplan_io)
handplan_strict_warnings(handplan_planning)

# handplan_metrics: measures of a path's quality beyond its length, the hand
# postures' naturalness against the PMD model (tools/metrics/).
add_library(handplan_metrics STATIC ${CMAKE_CURRENT_SOURCE_DIR}/metrics/naturalness.cpp)
target_include_directories(handplan_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/metrics)
target_link_libraries(handplan_metrics PUBLIC handplan::geometry)
handplan_strict_warnings(handplan_metrics)

# handplan_plot: SVG drawing and the benchmark's plots (tools/plot/).
add_library(handplan_plot STATIC ${CMAKE_CURRENT_SOURCE_DIR}/plot/svg.cpp ${CMAKE_CURRENT_SOURCE_DIR}/plot/bench_plot.cpp)
target_include_directories(handplan_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/plot)
target_link_libraries(handplan_plot PUBLIC handplan_io)
handplan_strict_warnings(handplan_plot)

# The viewer's data and page (tools/view/, docs/VIEWER.md).
add_subdirectory(view)
# handplan_options: strict, ranged command-line numbers (CLI11), shared by the
# handplan command and handplan-controller.
add_library(handplan_options STATIC ${CMAKE_CURRENT_SOURCE_DIR}/options/range_options.cpp)
target_include_directories(handplan_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/options)
target_link_libraries(handplan_options PUBLIC handplan_io CLI11::CLI11)
handplan_strict_warnings(handplan_options)
# The importers (tools/import/, optional: their libraries from Debian).
add_subdirectory(import)

# The handplan command.
file(GLOB _cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(handplan ${_cli_srcs})
target_link_libraries(handplan PRIVATE handplan_io handplan_planning handplan_metrics handplan_plot handplan_options
                                       handplan_view CLI11::CLI11)
if(TARGET handplan_import)
  target_link_libraries(handplan PRIVATE handplan_import)
  target_compile_definitions(handplan PRIVATE HANDPLAN_HAVE_IMPORT=1)
endif()
target_compile_definitions(handplan PRIVATE HANDPLAN_CLI_VERSION="${PROJECT_VERSION}" HANDPLAN_CLI_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
handplan_strict_warnings(handplan)
install(TARGETS handplan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The SIL rig (a scenario, the mock devices, the firmware configuration) and
# the 1 kHz controller process that drives the firmware API on it.
add_library(handplan_sil_rig STATIC ${CMAKE_CURRENT_SOURCE_DIR}/controller/sil_rig.cpp)
target_include_directories(handplan_sil_rig PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/controller)
target_link_libraries(handplan_sil_rig PUBLIC handplan_io handplan::firmware_api handplan::sim)
handplan_strict_warnings(handplan_sil_rig)
add_executable(handplan-controller ${CMAKE_CURRENT_SOURCE_DIR}/controller/handplan_controller.cpp)
target_link_libraries(handplan-controller PRIVATE handplan_sil_rig handplan_options CLI11::CLI11)
target_compile_definitions(handplan-controller PRIVATE HANDPLAN_CONTROLLER_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
handplan_strict_warnings(handplan-controller)

# One executable per file in tools/fit/ (fitting tools) and tools/dev/
# (developer's surveys and probes): HANDPLAN_BUILD_DEV_TOOLS.
if(HANDPLAN_BUILD_DEV_TOOLS)
  file(GLOB _dev_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fit/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/dev/*.cpp)
  foreach(_src ${_dev_srcs})
    get_filename_component(_name ${_src} NAME_WE)
    add_executable(${_name} ${_src})
    target_link_libraries(${_name} PRIVATE handplan_io handplan_fitting handplan_planning handplan_metrics CLI11::CLI11)
    handplan_strict_warnings(${_name})
  endforeach()
endif()

# Micro-benchmarks (Google Benchmark): one executable per file in tools/bench/.
if(HANDPLAN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB _bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  foreach(_src ${_bench_srcs})
    get_filename_component(_name ${_src} NAME_WE)
    add_executable(${_name} ${_src})
    target_link_libraries(${_name} PRIVATE handplan_io handplan::sim benchmark::benchmark)
    target_compile_definitions(${_name} PRIVATE HANDPLAN_BENCH_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
    handplan_strict_warnings(${_name})
  endforeach()
endif()

# The OMPL comparison (tools/ompl_bench/): only where libompl-dev is found.
add_subdirectory(ompl_bench)

# The Python module (tools/python/): where pybind11 is found.
add_subdirectory(python)

# Harder scenes and the scaling study (tools/scenes/, tools/scaling/).
add_subdirectory(scenes)
add_subdirectory(scaling)

# The large random sweep (tools/sweep/, docs/FUZZING.md).
add_subdirectory(sweep)

# Cross builds' host side: the firmware scenario generator, the result diff,
# the firmware's printing code built for this machine (tools/cross/, docs/CROSS.md).
add_subdirectory(cross)
