cmake_minimum_required(VERSION 3.25)
project(OpenSFWorkbench VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(OPENSF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OPENSF_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OPENSF_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(OPENSF_TSAN "Build with ThreadSanitizer (./dev tsan: the threading tests)" OFF)
option(OPENSF_FUZZ "Build only the libFuzzer targets (clang; ./dev fuzz uses build/fuzz)" OFF)

# Warnings for the project's own code only (third-party headers are SYSTEM).
add_library(opensf_warnings INTERFACE)
target_compile_options(opensf_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wcast-align -Wunused -Woverloaded-virtual
  -Wformat=2 -Wimplicit-fallthrough
  -Wno-missing-field-initializers)  # designated initialisers leave the rest defaulted on purpose

if(OPENSF_SANITIZE AND OPENSF_TSAN)
  message(FATAL_ERROR "OPENSF_SANITIZE (ASan) and OPENSF_TSAN cannot be combined: use two build folders")
endif()
if(OPENSF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(OPENSF_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# The fuzz build is its own tree: the few core sources the targets need,
# compiled by clang with libFuzzer, ASan and UBSan; nothing else.
if(OPENSF_FUZZ)
  set(OPENSF_BUILD_TESTS OFF)
  set(OPENSF_BUILD_BENCH OFF)
  add_subdirectory(third_party)
  enable_testing()
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(third_party)
add_subdirectory(core)
add_subdirectory(ui)
add_subdirectory(app)

if(OPENSF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
