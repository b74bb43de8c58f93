# handplan_check_no_heap_link(<wrap options>)
# Shows that the image's no-heap link bites: links heap_canary.cpp with the
# image's startup code, linker script and the --wrap options twice, with
# try_compile at configure time. Without heap calls it must link; with them
# (HANDPLAN_CANARY_USES_HEAP) it must fail with an undefined reference to each
# __wrap_ symbol below. Either surprise stops the configure.
function(handplan_check_no_heap_link wrap_options)
  set(_dir "${CMAKE_CURRENT_LIST_DIR}")
  set(_srcs "${_dir}/heap_canary.cpp" "${_dir}/startup.cpp" "${_dir}/board.cpp" "${_dir}/semihosting.cpp")
  set(_link -L${_dir} -T${_dir}/mps2_an500.ld ${wrap_options})
  # Link executables here, whatever the toolchain says for ordinary checks.
  set(CMAKE_TRY_COMPILE_TARGET_TYPE EXECUTABLE)

  try_compile(_clean_links "${CMAKE_CURRENT_BINARY_DIR}/no_heap_check/clean"
    SOURCES ${_srcs}
    CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${_dir}"
    COMPILE_DEFINITIONS -O0
    LINK_OPTIONS ${_link}
    CXX_STANDARD 17
    OUTPUT_VARIABLE _clean_out
    NO_CACHE)
  if(NOT _clean_links)
    message(FATAL_ERROR "no-heap check: the canary WITHOUT heap calls failed to link, so the check "
                        "proves nothing:\n${_clean_out}")
  endif()

  try_compile(_heap_links "${CMAKE_CURRENT_BINARY_DIR}/no_heap_check/heap"
    SOURCES ${_srcs}
    CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${_dir}"
    COMPILE_DEFINITIONS -O0 -DHANDPLAN_CANARY_USES_HEAP
    LINK_OPTIONS ${_link}
    CXX_STANDARD 17
    OUTPUT_VARIABLE _heap_out
    NO_CACHE)
  if(_heap_links)
    message(FATAL_ERROR "no-heap check: a program that calls malloc and operator new LINKED with the "
                        "image's --wrap options: the no-heap proof does not bite")
  endif()
  # Each entry point the canary calls: malloc, free, calloc, realloc, aligned_alloc,
  # newlib's reentrant malloc, new/delete (sized), new[]/delete[], nothrow new,
  # over-aligned new/delete.
  set(_expected __wrap_malloc __wrap_free __wrap_calloc __wrap_realloc __wrap_aligned_alloc __wrap__malloc_r
      __wrap__Znwj __wrap__ZdlPvj __wrap__Znaj __wrap__ZdaPv __wrap__ZnwjRKSt9nothrow_t
      __wrap__ZnwjSt11align_val_t __wrap__ZdlPvjSt11align_val_t)
  set(_missing "")
  foreach(_sym IN LISTS _expected)
    string(FIND "${_heap_out}" "undefined reference to `${_sym}'" _at)
    if(_at EQUAL -1)
      list(APPEND _missing ${_sym})
    endif()
  endforeach()
  if(_missing)
    message(FATAL_ERROR "no-heap check: the heap canary failed to link, but not (only) for the wrapped "
                        "symbols; missing: ${_missing}\n${_heap_out}")
  endif()
  list(LENGTH _expected _n)
  message(STATUS "no-heap link check: a heap call fails to link (${_n} wrapped entry points seen undefined), "
                 "the same program without one links")
endfunction()
