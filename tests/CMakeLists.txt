# doctest suites: one executable per area, every test case registered with ctest.
find_package(doctest REQUIRED)
include(doctest)

# Test support: doctest main (with sweep count/seed options) and the allocation
# counter (replaces operator new/delete and malloc & co. in normal builds; uses
# the sanitizer allocator hooks under ASan).
add_library(handplan_test_support STATIC support/test_main.cpp support/alloc_counter.cpp support/command.cpp)
target_include_directories(handplan_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(handplan_test_support PUBLIC doctest::doctest handplan::config)
target_compile_definitions(handplan_test_support PUBLIC
  HANDPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HANDPLAN_SHARED_DIR="${HANDPLAN_SHARED_DIR}"
  HANDPLAN_BINARY_DIR="${PROJECT_BINARY_DIR}")
handplan_strict_warnings(handplan_test_support)

# handplan_test_suite(<area> LIBS <targets...> [LABELS <labels...>])
# builds tests/<area>/*.cpp into handplan_tests_<area>.
function(handplan_test_suite area)
  cmake_parse_arguments(ARG "" "" "LIBS;LABELS" ${ARGN})
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  if(NOT _srcs)
    return()
  endif()
  # doctest_discover_tests hands ctest each test case name through a CMake
  # list, which splits a name at ';': the pieces then match no test case and
  # pass without running anything. Such names are refused here.
  foreach(_src IN LISTS _srcs)
    file(STRINGS ${_src} _semicolon_names REGEX "TEST_CASE\\(\"[^\"]*;")
    if(_semicolon_names)
      message(FATAL_ERROR "${_src}: a TEST_CASE name contains ';', which splits it in ctest; use ',' instead")
    endif()
  endforeach()
  set(_t handplan_tests_${area})
  add_executable(${_t} ${_srcs})
  # Unity batches: every test file parses doctest, Eigen and the planner
  # templates and optimizes the same instantiations again; batching them cuts
  # the suites' build time (CI builds them four times: host, ASan, two targets).
  set_target_properties(${_t} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
  # --whole-archive: the allocation counter's replacements of malloc/new must
  # be linked even though nothing references them by name.
  target_link_libraries(${_t} PRIVATE
    "$<LINK_LIBRARY:WHOLE_ARCHIVE,handplan_test_support>" ${ARG_LIBS})
  handplan_strict_warnings(${_t})
  doctest_discover_tests(${_t} PROPERTIES LABELS "${area};${ARG_LABELS}"
                         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endfunction()

handplan_test_suite(geometry LIBS handplan::geometry)
if(HANDPLAN_BUILD_TOOLS)
  # The planner suite's lazy-check fixtures (support/lazy_check_fixtures.*: a
  # ball world, random roadmaps): planner code, so a library of its own beside
  # handplan_test_support, which every suite links.
  add_library(handplan_test_lazy_fixtures STATIC support/lazy_check_fixtures.cpp)
  target_include_directories(handplan_test_lazy_fixtures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(handplan_test_lazy_fixtures PUBLIC doctest::doctest handplan::planner)
  handplan_strict_warnings(handplan_test_lazy_fixtures)
  handplan_test_suite(planner LIBS handplan::planner handplan_io handplan_planning handplan_test_lazy_fixtures)
  handplan_test_suite(tools LIBS handplan_io handplan_fitting handplan_planning handplan_metrics)
  # The CLI tests start the handplan command through a shell; in a cross build
  # it is a target binary, so it runs through the same emulator as the tests.
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " _hp_emulator)
  string(STRIP "${_hp_emulator} $<TARGET_FILE:handplan>" _hp_cli)
  target_compile_definitions(handplan_tests_tools PRIVATE HANDPLAN_CLI="${_hp_cli}" HANDPLAN_PROJECT_VERSION="${PROJECT_VERSION}")
  add_dependencies(handplan_tests_tools handplan)
  # handplan-controller's arguments and outcomes (test_hostile_input.cpp).
  string(STRIP "${_hp_emulator} $<TARGET_FILE:handplan-controller>" _hp_controller)
  target_compile_definitions(handplan_tests_tools PRIVATE HANDPLAN_CONTROLLER="${_hp_controller}")
  add_dependencies(handplan_tests_tools handplan-controller)
  # The scene generator and checks (tools/scenes), the scaling study and its
  # program (tools/scaling; started like the CLI, through the emulator if any).
  target_link_libraries(handplan_tests_tools PRIVATE handplan_scenes handplan_scaling handplan_view handplan_sweep)
  string(STRIP "${_hp_emulator} $<TARGET_FILE:handplan-scaling>" _hp_scaling)
  target_compile_definitions(handplan_tests_tools PRIVATE HANDPLAN_SCALING="${_hp_scaling}")
  add_dependencies(handplan_tests_tools handplan-scaling)
  # handplan-ompl-bench's test (test_ompl_bench.cpp) exists only where the
  # program is built (libompl-dev found, tools/ompl_bench/CMakeLists.txt).
  if(TARGET handplan-ompl-bench)
    target_compile_definitions(handplan_tests_tools PRIVATE HANDPLAN_OMPL_BENCH="$<TARGET_FILE:handplan-ompl-bench>")
    add_dependencies(handplan_tests_tools handplan-ompl-bench)
  endif()
  # The firmware image's scenario and printing code, checked on this machine.
  target_link_libraries(handplan_tests_tools PRIVATE handplan_firmware_host)
  # The importers (tools/import/): only where they are built.
  if(TARGET handplan_import)
    find_package(tinyxml2 REQUIRED)
    handplan_test_suite(import LIBS handplan_import handplan_planning tinyxml2::tinyxml2)
    target_compile_definitions(handplan_tests_import PRIVATE HANDPLAN_CLI="${_hp_cli}")
    add_dependencies(handplan_tests_import handplan)
  endif()
  handplan_test_suite(sil LIBS handplan::sim handplan::planner handplan_io handplan_sil_rig LABELS sil)
  # The firmware's SIL tests once more against the connect-only library (the
  # MCU board's build, handplan::firmware_api_connect_only): the same plan ->
  # execute sweep, the same misuse and no-heap checks, and FIND PATH refused.
  if(NOT CMAKE_CROSSCOMPILING)
    set(_t handplan_tests_firmware_connect_only)
    add_executable(${_t} sil/test_firmware.cpp ${PROJECT_SOURCE_DIR}/tools/controller/sil_rig.cpp)
    target_include_directories(${_t} PRIVATE ${PROJECT_SOURCE_DIR}/tools/controller)
    target_compile_definitions(${_t} PRIVATE HANDPLAN_TEST_FIRMWARE_CONNECT_ONLY=1)
    target_link_libraries(${_t} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,handplan_test_support>"
      handplan_io handplan::firmware_api_connect_only handplan::sim)
    handplan_strict_warnings(${_t})
    doctest_discover_tests(${_t} TEST_PREFIX "connect_only: " PROPERTIES LABELS "sil;firmware_connect_only"
                           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endif()
endif()
add_subdirectory(c_api)
# Host-only tests run by interpreters (none in cross or sanitizer builds): the
# benchmark plots (Python's standard library), the Python module's unittest,
# and the viewer in headless Chromium driven by Node (docs/VIEWER.md; exit 77,
# a skip, without Chromium or playwright-core).
if(HANDPLAN_BUILD_TOOLS AND NOT CMAKE_CROSSCOMPILING AND NOT HANDPLAN_SANITIZE)
  find_program(HANDPLAN_TEST_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(HANDPLAN_TEST_PYTHON)
    set(_hp_ompl_bench "")
    if(TARGET handplan-ompl-bench)
      set(_hp_ompl_bench "$<TARGET_FILE:handplan-ompl-bench>")
    endif()
    add_test(NAME tools.plots COMMAND ${HANDPLAN_TEST_PYTHON} -m unittest -v test_plots
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/plots)
    set_tests_properties(tools.plots PROPERTIES LABELS "tools" TIMEOUT 300 ENVIRONMENT
      "HANDPLAN_CLI=$<TARGET_FILE:handplan>;HANDPLAN_OMPL_BENCH=${_hp_ompl_bench};HANDPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endif()
  if(TARGET handplan_python)
    add_test(NAME python.bindings COMMAND ${HANDPLAN_PYTHON} -m unittest -v test_handplan
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python.bindings PROPERTIES LABELS "python" TIMEOUT 300 ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;HANDPLAN_CLI=$<TARGET_FILE:handplan>;HANDPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endif()
  find_program(HANDPLAN_NODE node)
  if(HANDPLAN_NODE)
    add_test(NAME viewer.chromium
             COMMAND ${HANDPLAN_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer_test.mjs --handplan $<TARGET_FILE:handplan>
                     --source ${PROJECT_SOURCE_DIR} --out ${PROJECT_BINARY_DIR}/viewer-test)
    set_tests_properties(viewer.chromium PROPERTIES LABELS "viewer" SKIP_RETURN_CODE 77 TIMEOUT 180)
  else()
    message(STATUS "viewer test: no node, not registered")
  endif()
endif()
if(HANDPLAN_FUZZ AND HANDPLAN_BUILD_TOOLS)
  add_subdirectory(fuzz)
endif()
# The 1 kHz controller process, run for real (it sleeps on the wall clock: the
# default scenario takes ~9 s); exit 0 = goal reached without contact.
if(HANDPLAN_BUILD_TOOLS)
  add_test(NAME controller.default_run COMMAND handplan-controller --no-realtime)
  set_tests_properties(controller.default_run PROPERTIES LABELS "sil;controller" TIMEOUT 300)
endif()
# The installed package test builds a consumer without the sanitizer flags the
# instrumented archives need, so it runs in the normal build only; and with the
# host's compiler, so not in cross builds.
if(NOT HANDPLAN_SANITIZE AND NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(install)
endif()
