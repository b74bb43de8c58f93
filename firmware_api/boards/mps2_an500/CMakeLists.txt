# The bare-metal firmware image for QEMU's mps2-an500 board (Cortex-M7), built
# in a cortex-m7.cmake configure (docs/CROSS.md):
#  - the scenario and its robot are generated from config/*.json at build time
#    by handplan_embed_scenario (tools/cross/), a HOST program: taken from
#    HANDPLAN_EMBED_SCENARIO if given (CI passes the release build's), else
#    built here by a nested host configure of this source tree (ExternalProject,
#    host compiler, only that target);
#  - the link proves the image uses no heap: every allocation entry point of
#    newlib and libstdc++ is --wrap'ed to an undefined __wrap_ symbol, and a
#    configure-time check shows that a heap call then fails to link.
include(ExternalProject)

set(HANDPLAN_FIRMWARE_SCENARIO "${PROJECT_SOURCE_DIR}/config/scenarios/iros09-scenario1.json" CACHE FILEPATH
    "Scenario compiled into the firmware image")
set(HANDPLAN_FIRMWARE_STEP_BUDGET 10 CACHE STRING "Collision checks per handplan_plan_step in the image")
# The firmware API's static context is sized by the capacity profile
# (HANDPLAN_MCU_PROFILE, config/include/handplan/config/capacities.hpp).
set(HANDPLAN_EMBED_SCENARIO "" CACHE FILEPATH
    "A host build of handplan_embed_scenario (empty: build one with the host compiler)")
set(HANDPLAN_HOST_TOOLS_JOBS 1 CACHE STRING "Parallel jobs of the nested host build of the generator")

# ---- the host generator ------------------------------------------------------
if(HANDPLAN_EMBED_SCENARIO)
  set(_hp_gen "${HANDPLAN_EMBED_SCENARIO}")
  set(_hp_gen_target "")
else()
  set(_hp_host_dir "${CMAKE_BINARY_DIR}/host-tools")
  set(_hp_gen "${_hp_host_dir}/tools/cross/handplan_embed_scenario")
  ExternalProject_Add(handplan_host_tools
    SOURCE_DIR "${PROJECT_SOURCE_DIR}"
    BINARY_DIR "${_hp_host_dir}"
    CMAKE_ARGS -DCMAKE_BUILD_TYPE=Release -DHANDPLAN_BUILD_TESTS=OFF -DHANDPLAN_BUILD_BENCHMARKS=OFF
               -DHANDPLAN_BUILD_OMPL_BENCH=OFF -DHANDPLAN_WERROR=${HANDPLAN_WERROR}
    BUILD_COMMAND ${CMAKE_COMMAND} --build "${_hp_host_dir}" --target handplan_embed_scenario
                  --parallel ${HANDPLAN_HOST_TOOLS_JOBS}
    BUILD_BYPRODUCTS "${_hp_gen}"
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON)
  set(_hp_gen_target handplan_host_tools)
endif()

# ---- the embedded scenarios, generated from JSON ------------------------------
# handplan_embed(<dir> <scenario.json>): embedded_scenario.{hpp,cpp} in <dir>.
file(GLOB _hp_robot_files CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/config/robots/*.json")
function(handplan_embed dir scenario)
  add_custom_command(
    OUTPUT "${dir}/embedded_scenario.hpp" "${dir}/embedded_scenario.cpp"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${dir}"
    COMMAND "${_hp_gen}" "${scenario}" --out-dir "${dir}"
    DEPENDS "${_hp_gen}" ${_hp_gen_target} "${scenario}" ${_hp_robot_files}
    COMMENT "Generating the embedded scenario from ${scenario}"
    VERBATIM)
endfunction()
set(_hp_gen_dir "${CMAKE_CURRENT_BINARY_DIR}/embedded")
handplan_embed("${_hp_gen_dir}" "${HANDPLAN_FIRMWARE_SCENARIO}")
# The paper's second scenario, planned by an image of its own.
set(HANDPLAN_FIRMWARE_SCENARIO2 "${PROJECT_SOURCE_DIR}/config/scenarios/iros09-scenario2.json" CACHE FILEPATH
    "Scenario compiled into the second planner image (handplan_mps2_an500_scenario2)")
set(_hp_gen_dir2 "${CMAKE_CURRENT_BINARY_DIR}/embedded-scenario2")
handplan_embed("${_hp_gen_dir2}" "${HANDPLAN_FIRMWARE_SCENARIO2}")

# ---- the no-heap link ----------------------------------------------------------
# 32-bit ARM: size_t is unsigned int, so operator new(size_t) is _Znwj.
set(HANDPLAN_HEAP_SYMBOLS
  malloc free calloc realloc reallocf reallocarray memalign aligned_alloc posix_memalign valloc pvalloc
  _malloc_r _free_r _calloc_r _realloc_r _reallocf_r _memalign_r _valloc_r _pvalloc_r _cfree_r
  _sbrk _sbrk_r
  _Znwj _Znaj _ZnwjRKSt9nothrow_t _ZnajRKSt9nothrow_t
  _ZnwjSt11align_val_t _ZnajSt11align_val_t _ZnwjSt11align_val_tRKSt9nothrow_t _ZnajSt11align_val_tRKSt9nothrow_t
  _ZdlPv _ZdaPv _ZdlPvj _ZdaPvj _ZdlPvRKSt9nothrow_t _ZdaPvRKSt9nothrow_t
  _ZdlPvSt11align_val_t _ZdaPvSt11align_val_t _ZdlPvjSt11align_val_t _ZdaPvjSt11align_val_t
  _ZdlPvSt11align_val_tRKSt9nothrow_t _ZdaPvSt11align_val_tRKSt9nothrow_t)
set(_hp_wrap_options "")
foreach(_sym IN LISTS HANDPLAN_HEAP_SYMBOLS)
  list(APPEND _hp_wrap_options "-Wl,--wrap=${_sym}")
endforeach()
set(_hp_ld "${CMAKE_CURRENT_SOURCE_DIR}/mps2_an500.ld")

# The proof must bite: the same link options with one call into the heap must
# fail, naming the wrapped symbol; the same program without it must link.
include(${CMAKE_CURRENT_SOURCE_DIR}/no_heap_check.cmake)
handplan_check_no_heap_link("${_hp_wrap_options}")

# ---- the images ------------------------------------------------------------------
find_program(HANDPLAN_ARM_SIZE arm-none-eabi-size REQUIRED)
# handplan_board_image(<target> [LINKER_SCRIPT <file>] <sources...>): startup,
# the linker script (mps2_an500.ld unless given), the no-heap link; prints its
# size after the link.
function(handplan_board_image target)
  cmake_parse_arguments(PARSE_ARGV 1 _img "" "LINKER_SCRIPT" "")
  set(_ld "${_hp_ld}")
  if(_img_LINKER_SCRIPT)
    set(_ld "${_img_LINKER_SCRIPT}")
  endif()
  add_executable(${target} startup.cpp board.cpp semihosting.cpp ${_img_UNPARSED_ARGUMENTS})
  set_target_properties(${target} PROPERTIES SUFFIX ".elf"
    LINK_DEPENDS "${_ld};${CMAKE_CURRENT_SOURCE_DIR}/image_sections.ld")
  target_include_directories(${target} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  handplan_strict_warnings(${target})
  target_link_options(${target} PRIVATE "-L${CMAKE_CURRENT_SOURCE_DIR}"
    "-T${_ld}" "-Wl,-Map=$<TARGET_FILE_DIR:${target}>/${target}.map" ${_hp_wrap_options})
  add_custom_command(TARGET ${target} POST_BUILD COMMAND "${HANDPLAN_ARM_SIZE}" "$<TARGET_FILE:${target}>" VERBATIM)
endfunction()

# handplan_planner_image(<target> <generated dir> <devices source> [FIRMWARE <library>]
#                        [LINKER_SCRIPT <file>]): the embedded scenario planned through the C
# firmware API on the devices; the API is handplan::firmware_api_connect_only (the default
# planner only) unless FIRMWARE names another.
function(handplan_planner_image target gen_dir devices)
  cmake_parse_arguments(PARSE_ARGV 3 _pi "" "FIRMWARE" "")
  set(_fw handplan::firmware_api_connect_only)
  if(_pi_FIRMWARE)
    set(_fw ${_pi_FIRMWARE})
  endif()
  handplan_board_image(${target} ${_pi_UNPARSED_ARGUMENTS}
    decimal.cpp json_writer.cpp plan_json.cpp image_app.cpp ${devices} main.cpp "${gen_dir}/embedded_scenario.cpp")
  target_include_directories(${target} PRIVATE "${gen_dir}")
  target_compile_definitions(${target} PRIVATE HANDPLAN_IMAGE_STEP_BUDGET=${HANDPLAN_FIRMWARE_STEP_BUDGET})
  target_link_libraries(${target} PRIVATE ${_fw} handplan::planner)
endfunction()

# The planner images: scenario 1 and 2 with the default planner (PMD-Connect)
# on the SIL mock devices.
handplan_planner_image(handplan_mps2_an500 "${_hp_gen_dir}" mock_devices.cpp)
target_link_libraries(handplan_mps2_an500 PRIVATE handplan::sim)
handplan_planner_image(handplan_mps2_an500_scenario2 "${_hp_gen_dir2}" mock_devices.cpp)
target_link_libraries(handplan_mps2_an500_scenario2 PRIVATE handplan::sim)
# The same two with FIND PATH (HANDPLAN_PLANNER_PMD) for its figures: the full
# firmware library, whose context holds FIND PATH's roadmap.
handplan_planner_image(handplan_mps2_an500_pmd "${_hp_gen_dir}" mock_devices.cpp FIRMWARE handplan::firmware_api)
handplan_planner_image(handplan_mps2_an500_scenario2_pmd "${_hp_gen_dir2}" mock_devices.cpp
  FIRMWARE handplan::firmware_api)
foreach(_img handplan_mps2_an500_pmd handplan_mps2_an500_scenario2_pmd)
  target_link_libraries(${_img} PRIVATE handplan::sim)
  target_compile_definitions(${_img} PRIVATE HANDPLAN_IMAGE_PLANNER=HANDPLAN_PLANNER_PMD)
endforeach()

# The mock-free size check: the default planner image with the board stub in
# place of the SIL mock, linked for a real part's memory map (stm32h743.ld);
# the link fails when it does not fit, so the build fails. Built, not run.
handplan_planner_image(handplan_stm32h743_size_check "${_hp_gen_dir}" stub_devices.cpp
  LINKER_SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/stm32h743.ld")

# The libm probe: newlib's sin, cos and pow on a seeded input stream, for the
# host to compare with its own (tools/cross/libm_diff.cpp).
handplan_board_image(handplan_libm_probe libm_probe_main.cpp)
