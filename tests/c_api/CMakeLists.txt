# The firmware API from C: every public header compiles on its own as C99
# with -pedantic (one generated translation unit per header), and a C program
# calls the API (linked with the C++ core like any C controller would be).
file(GLOB _headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/firmware_api/include/handplan/*.h)
set(_units)
foreach(_h ${_headers})
  get_filename_component(_name ${_h} NAME_WE)
  set(_unit ${CMAKE_CURRENT_BINARY_DIR}/alone_${_name}.c)
  file(CONFIGURE OUTPUT ${_unit} CONTENT "/* ${_name}.h on its own */\n#include \"handplan/${_name}.h\"\nint handplan_alone_${_name}(void) { return 0; }\n")
  list(APPEND _units ${_unit})
endforeach()
add_executable(handplan_c_api_test c_api_test.c ${_units})
set_target_properties(handplan_c_api_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                                                 LINKER_LANGUAGE CXX)
target_compile_options(handplan_c_api_test PRIVATE -Wall -Wextra -pedantic -Werror)
target_link_libraries(handplan_c_api_test PRIVATE handplan::firmware_api)
add_test(NAME c_api.headers_and_calls COMMAND handplan_c_api_test)
set_tests_properties(c_api.headers_and_calls PROPERTIES LABELS "c_api") 
