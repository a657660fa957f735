cmake_minimum_required(VERSION 3.25)
project(tandem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# The curated warning set of DESIGN.md, as errors, for our code only (targets below).
set(TANDEM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
                    -Woverloaded-virtual -Werror)

# Sanitizer builds (`make test-sanitize`): -DTANDEM_SANITIZE=address,undefined (or one of them).
# Every target, PCH included, gets the same flags. Assertions stay on whatever the build type:
# NDEBUG is removed (so Eigen's eigen_assert checks sizes and indices) and libstdc++'s
# _GLIBCXX_ASSERTIONS checks operator[], front() and the <random> preconditions. UBSan stops at
# the first report (-fno-sanitize-recover=all), so a report fails its test.
set(TANDEM_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list (address,undefined); empty: none")
if(TANDEM_SANITIZE)
  foreach(lang C CXX)
    foreach(cfg "" _RELEASE _RELWITHDEBINFO _MINSIZEREL _DEBUG)
      string(REPLACE "-DNDEBUG" "" CMAKE_${lang}_FLAGS${cfg} "${CMAKE_${lang}_FLAGS${cfg}}")
    endforeach()
  endforeach()
  add_compile_options(-fsanitize=${TANDEM_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -D_GLIBCXX_ASSERTIONS)
  add_link_options(-fsanitize=${TANDEM_SANITIZE})
endif()
option(TANDEM_BENCH "Build the benchmarks (bench/)" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)  # the live server's io thread
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(mujoco REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
# CBC (MILP of the scheduler) ships no CMake config, only pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc)

# KDL ships no imported target; its headers need Eigen.
add_library(kdl_iface INTERFACE)
target_link_libraries(kdl_iface INTERFACE ${orocos_kdl_LIBRARIES} Eigen3::Eigen)

# ALGLIB ships neither CMake config nor pkg-config. GPL: test and benchmark oracle only.
find_path(ALGLIB_INCLUDE_DIR optimization.h PATHS /usr/include/libalglib REQUIRED)
find_library(ALGLIB_LIBRARY alglib REQUIRED)
add_library(alglib_iface INTERFACE)
target_include_directories(alglib_iface SYSTEM INTERFACE ${ALGLIB_INCLUDE_DIR})
target_link_libraries(alglib_iface INTERFACE ${ALGLIB_LIBRARY})

# Where data files live (models/, scenarios/) when a binary runs from the build tree.
set(TANDEM_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

enable_testing()
include(GoogleTest)

# Precompiled headers (build speed only, DESIGN's 15-minute budget): the standard, Eigen, yaml-cpp
# and fmt headers nearly every translation unit parses, compiled once in tandem_core and reused
# by every library; the same plus GoogleTest once in tandem_core_tests for every test binary.
# Halves the build on 2 cores. -DTANDEM_PCH=OFF for tools that do not understand GCC's .gch.
option(TANDEM_PCH "Use precompiled headers" ON)
set(TANDEM_PCH_HEADERS <algorithm> <array> <cmath> <cstdint> <filesystem> <functional> <limits>
                       <memory> <optional> <random> <sstream> <string> <string_view> <vector>
                       <Eigen/Dense> <yaml-cpp/yaml.h> <fmt/format.h>)
# Unity builds (build speed only): each target's sources compiled 8 to a translation unit, so the
# Eigen kernels they share are instantiated and optimised once. These files define file-local
# helpers under the same names as a neighbour's (u(), kUnitTolerance, kDt, MethodSummary, a test
# Body), so they stay alone. Shared constants: core/numbers.hpp, core/minimum_jerk_shape.hpp.
option(TANDEM_UNITY "Unity builds (8 sources per translation unit)" ON)
set(TANDEM_UNITY_SKIP
    motion/quaternion_dmp.cpp motion/taught_path.cpp prediction/test/segmentation_test.cpp
    scheduling/line_simulation.cpp scheduling/milp_scheduler.cpp scheduling/replan.cpp
    scheduling/schedule.cpp
    interaction/test/tool_identification_test.cpp app/schedule_command.cpp
    app/scheduling_runner.cpp
    app/live_server.cpp)  # Boost.Beast: in this one translation unit only (deps.md, 14 s / 550 MB)
list(TRANSFORM TANDEM_UNITY_SKIP PREPEND ${PROJECT_SOURCE_DIR}/src/tandem/)
foreach(f ${TANDEM_UNITY_SKIP})
  if(NOT EXISTS ${f})
    message(FATAL_ERROR "TANDEM_UNITY_SKIP lists ${f}, which does not exist (renamed? update the list)")
  endif()
endforeach()
function(tandem_use_unity target)
  if(TANDEM_UNITY)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
    set_source_files_properties(${TANDEM_UNITY_SKIP} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  endif()
endfunction()

# tandem_use_pch(<target> lib|test)
function(tandem_use_pch target kind)
  if(NOT TANDEM_PCH)
    return()
  endif()
  if(kind STREQUAL "lib")
    set(owner tandem_core)
    set(headers ${TANDEM_PCH_HEADERS})
  else()
    set(owner tandem_core_tests)
    set(headers ${TANDEM_PCH_HEADERS} <gtest/gtest.h>)
  endif()
  if(target STREQUAL owner)
    target_precompile_headers(${target} PRIVATE ${headers})
  else()
    target_precompile_headers(${target} REUSE_FROM ${owner})
  endif()
endfunction()

# tandem_module(<name> DEPS ...) : one library per module from src/tandem/<name>/*.cpp
# (main.cpp excluded), its tests from test/*_test.cpp.
function(tandem_module name)
  cmake_parse_arguments(M "" "" "DEPS;TEST_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/tandem/${name}/*.cpp)
  # main.cpp is the executable; malloc_guard.cpp replaces malloc, for test binaries only.
  list(FILTER sources EXCLUDE REGEX "/(main|malloc_guard)\\.cpp$")
  add_library(tandem_${name} STATIC ${sources})
  target_include_directories(tandem_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(tandem_${name} PRIVATE ${TANDEM_WARNINGS})
  target_link_libraries(tandem_${name} PUBLIC ${M_DEPS})
  tandem_use_pch(tandem_${name} lib)
  tandem_use_unity(tandem_${name})
  file(GLOB tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/tandem/${name}/test/*_test.cpp)
  if(tests)
    add_executable(tandem_${name}_tests ${tests})
    target_compile_options(tandem_${name}_tests PRIVATE ${TANDEM_WARNINGS})
    target_compile_definitions(tandem_${name}_tests PRIVATE TANDEM_DATA_DIR="${TANDEM_DATA_DIR}")
    target_link_libraries(tandem_${name}_tests PRIVATE tandem_${name} tandem_test_support
                          ${M_TEST_DEPS} GTest::gtest_main)
    tandem_use_pch(tandem_${name}_tests test)
    tandem_use_unity(tandem_${name}_tests)
    # Each test is labelled with its module (ctest -L safety, -LE app).
    gtest_discover_tests(tandem_${name}_tests DISCOVERY_TIMEOUT 60
                         WORKING_DIRECTORY ${PROJECT_BINARY_DIR} PROPERTIES LABELS ${name})
  endif()
endfunction()

add_subdirectory(src/tandem)
if(TANDEM_BENCH)
  add_subdirectory(bench)
endif()
