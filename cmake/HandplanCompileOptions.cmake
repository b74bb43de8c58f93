# Compile options shared by every project target.
# -ffp-contract=off everywhere: no fused multiply-add reassociation, so host and
# cross builds differ only where libm or vectorized reductions do.
add_compile_options(-ffp-contract=off)
if(HANDPLAN_HOST_ISA STREQUAL "avx2")
  add_compile_options(-mavx2)
elseif(HANDPLAN_HOST_ISA STREQUAL "avx512")
  # Eigen refuses AVX-512 without FMA and then fuses in its own packet
  # products; simd.hpp's lanes never fuse, and -ffp-contract=off keeps the
  # compiler from fusing anything else.
  # GCC 12 warns falsely here: -W(maybe-)uninitialized on avx512fintrin.h's
  # own _mm512_undefined_pd (GCC bug 105593), and -Warray-bounds on Eigen's
  # 8-double packet loads of fixed-capacity vectors, which run only when the
  # size allows. The other builds keep the three warnings.
  add_compile_options(-mavx512f -mfma)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    add_compile_options(-Wno-maybe-uninitialized -Wno-uninitialized -Wno-array-bounds)
  endif()
endif()

if(HANDPLAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(HANDPLAN_SANITIZE=1)
endif()
if(HANDPLAN_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Strict warnings for the project's own code only; Eigen and libccd come in as
# system includes (imported targets already mark them SYSTEM).
function(handplan_strict_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wnull-dereference
    -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
  if(HANDPLAN_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# A core library: static, strict, no exceptions needed by its code (it throws
# nothing; host tools that link it may still use exceptions themselves).
function(handplan_core_library name)
  # Usage: handplan_core_library(<name> DEPENDS <targets...>)
  cmake_parse_arguments(ARG "" "" "DEPENDS" ${ARGN})
  file(GLOB_RECURSE _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
  add_library(${name} STATIC ${_srcs})
  add_library(handplan::${name} ALIAS ${name})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${name} PUBLIC cxx_std_17)
  target_link_libraries(${name} PUBLIC ${ARG_DEPENDS})
  handplan_strict_warnings(${name})
  # The core throws nothing: build it so that it cannot.
  target_compile_options(${name} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
  set_target_properties(${name} PROPERTIES OUTPUT_NAME handplan_${name} EXPORT_NAME ${name})
  install(TARGETS ${name} EXPORT handplanTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
