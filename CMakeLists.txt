cmake_minimum_required(VERSION 3.25)
project(motion VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(MOTION_WERROR "Treat warnings as errors" OFF)
option(MOTION_CCACHE "Compile through ccache when it is installed" ON)
option(MOTION_NATIVE "Optimise for the build machine (-march=native)" ON)
option(MOTION_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MOTION_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MOTION_BUILD_BENCH "Build the Google Benchmark suites" ON)
option(MOTION_CLIENT_RENDER "motionctl generate --render draws (links cairo); OFF: the server image's motionctl" ON)
# The libFuzzer harnesses (fuzz/, clang only; the `fuzz` preset, scripts/fuzz.sh): the engine,
# the proto code and the harnesses, nothing else.
option(MOTION_FUZZ "Build the libFuzzer harnesses instead of the project" OFF)

# ccache: a rebuild of unchanged sources (another build folder or a fresh clone, as CI
# makes) is served from the cache. Paths inside the checkout are hashed relative to it
# (base_dir) and the build folder is left out of the hash (hash_dir off), so clones in
# different folders share one cache; ccache rechecks every included header's content.
if(MOTION_CCACHE)
  find_program(MOTION_CCACHE_PROGRAM ccache)
  if(MOTION_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER
        "${CMAKE_COMMAND}" -E env "CCACHE_BASEDIR=${CMAKE_SOURCE_DIR}" CCACHE_NOHASHDIR=1 "${MOTION_CCACHE_PROGRAM}")
    message(STATUS "Compiling through ${MOTION_CCACHE_PROGRAM}")
  endif()
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
# GCC 12 reports -Wmaybe-uninitialized inside its own AVX-512 intrinsics when
# Eigen kernels are inlined (a known false positive, GCC PR 105593), and
# -Wrestrict inside libstdc++'s char_traits for `"literal" + std::string`
# chains at -O3 (GCC PR 105651, fixed in GCC 13).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-maybe-uninitialized -Wno-restrict)
endif()
if(MOTION_WERROR)
  add_compile_options(-Werror)
endif()
if(MOTION_NATIVE)
  add_compile_options(-march=native)
endif()
if(MOTION_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MOTION_FUZZ)
  # Coverage for libFuzzer everywhere; the harnesses link its main (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# The GEMM kernels (core/ops/gemm_block.cpp): Debian's pthread build of OpenBLAS.
find_package(OpenBLAS 0.3 REQUIRED CONFIG)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# motionctl bench --http parses the answers with simdjson (docs/benchmarks.md, HTTP/JSON).
find_package(simdjson 3 REQUIRED)

# Where the read-only reference material lives (goldens, spec, sample data).
# Default: $MOTION_SHARED_DIR at configure time, else ../shared beside the checkout.
if(DEFINED ENV{MOTION_SHARED_DIR})
  set(MOTION_SHARED_DIR_DEFAULT "$ENV{MOTION_SHARED_DIR}")
else()
  set(MOTION_SHARED_DIR_DEFAULT "${CMAKE_SOURCE_DIR}/../shared")
endif()
set(MOTION_SHARED_DIR "${MOTION_SHARED_DIR_DEFAULT}" CACHE PATH "The shared reference folder")

if(MOTION_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
endif()

# motion_add_test(NAME src...): a GoogleTest binary registered with ctest.
function(motion_add_test name)
  if(NOT MOTION_BUILD_TESTS)
    return()
  endif()
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE motion_core motion_test_support GTest::gmock GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "MOTION_SHARED_DIR=${MOTION_SHARED_DIR}")
endfunction()

add_subdirectory(core)
if(MOTION_FUZZ)
  find_package(Protobuf REQUIRED)
  find_package(gRPC CONFIG REQUIRED)
  add_subdirectory(proto)
  add_subdirectory(fuzz)
  return()
endif()
if(MOTION_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(MOTION_BUILD_BENCH)
  add_subdirectory(bench)
endif()
add_subdirectory(render)
add_subdirectory(tools)

# The gRPC service: proto -> server -> core, and the CLI client.
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(spdlog REQUIRED)
find_package(prometheus-cpp CONFIG REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_subdirectory(proto)
add_subdirectory(server)
add_subdirectory(client)
if(MOTION_BUILD_TESTS)
  add_subdirectory(tests/adversarial)
  add_subdirectory(tests/clients)
endif()
