# libFuzzer targets for everything that reads outside input: recording
# metadata, presets, --set and depth PNGs. Configured on its own
# (OPENSF_FUZZ=ON, clang-14: ./dev fuzz, ./dev test) and kept lean: only the
# core sources the targets reach are compiled, not the whole core.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "OPENSF_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
endif()

set(OPENSF_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g)
add_library(opensf_fuzz_core STATIC
  ${PROJECT_SOURCE_DIR}/core/util/file_util.cpp
  ${PROJECT_SOURCE_DIR}/core/camera/intrinsics.cpp
  ${PROJECT_SOURCE_DIR}/core/params/param_table.cpp
  ${PROJECT_SOURCE_DIR}/core/params/preset.cpp
  ${PROJECT_SOURCE_DIR}/core/io/depth_png.cpp
  ${PROJECT_SOURCE_DIR}/core/io/recording.cpp
  ${PROJECT_SOURCE_DIR}/app/cli/param_options.cpp
)
target_include_directories(opensf_fuzz_core PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/app)
target_compile_options(opensf_fuzz_core PUBLIC ${OPENSF_FUZZ_FLAGS})
target_link_options(opensf_fuzz_core PUBLIC -fsanitize=address,undefined)
target_link_libraries(opensf_fuzz_core
  PUBLIC opensf::opencv opensf::eigen opensf::json opensf::cli11
  PRIVATE opensf_warnings)

# Each target: the fuzzer binary, and a ctest that runs it over its seed
# corpus (tests/fuzz/corpus/<name>, which also keeps every input that once
# crashed) plus a short fixed number of mutations. New inputs go to the build
# tree, never into the source tree.
set(OPENSF_FUZZ_TEST_RUNS 2000 CACHE STRING "libFuzzer -runs for each fuzz test in ctest")
foreach(name recording_metadata preset set_option depth_png)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE opensf_fuzz_core opensf_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/corpus-new/${name})
  set(max_len 8192)
  if(name STREQUAL "depth_png")
    set(max_len 65536)  # a whole small frame fits
  endif()
  file(MAKE_DIRECTORY ${out} ${CMAKE_CURRENT_BINARY_DIR}/crashes)
  add_test(NAME fuzz.${name}
    COMMAND fuzz_${name} -runs=${OPENSF_FUZZ_TEST_RUNS} -seed=1 -max_len=${max_len} -rss_limit_mb=2048
            -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/crashes/${name}-
            ${out} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz.${name} PROPERTIES TIMEOUT 300
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endforeach()
