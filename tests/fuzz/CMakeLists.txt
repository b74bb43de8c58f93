# libFuzzer targets (HANDPLAN_FUZZ, clang): one per input format or API
# surface (docs/FUZZING.md). Each is also a ctest test that runs its committed
# seeds and every regression input once (label fuzz, through run_fuzz.sh,
# which also makes the timed runs).
set(_hp_fuzz_targets scenario robot geometry pmd limits result validate c_api)
foreach(_t ${_hp_fuzz_targets})
  add_executable(fuzz_${_t} fuzz_${_t}.cpp)
  target_include_directories(fuzz_${_t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${_t} PRIVATE handplan_io handplan_planning)
  target_link_options(fuzz_${_t} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${_t} PRIVATE HANDPLAN_FUZZ_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  handplan_strict_warnings(fuzz_${_t})
  add_test(NAME fuzz.${_t}.inputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh ${PROJECT_BINARY_DIR} 0 ${_t})
  set_tests_properties(fuzz.${_t}.inputs PROPERTIES LABELS fuzz TIMEOUT 600)
endforeach()
target_link_libraries(fuzz_c_api PRIVATE handplan_sil_rig)
