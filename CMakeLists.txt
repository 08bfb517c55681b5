cmake_minimum_required(VERSION 3.20)
project(whipple VERSION 0.1.0 LANGUAGES CXX)

# One build for the solver library, the study orchestrator, the store, the
# reports, the tests and the benchmarks. Sources are globbed per folder so a
# new file in a concern's folder joins its library without editing this file.

option(WHIPPLE_OPENMP      "Parallelise the particle loops with OpenMP"    ON)
option(WHIPPLE_NATIVE      "Optimise for this machine's CPU (-march=native)" ON)
option(WHIPPLE_TESTS       "Build the GoogleTest suites"                  ON)
option(WHIPPLE_BENCHMARKS  "Build the Google Benchmark programs"          ON)
option(WHIPPLE_SLOW_TESTS  "Register the long physics runs with ctest"    OFF)
option(WHIPPLE_SANITIZE    "Build with address and undefined-behaviour sanitizers" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(WHIPPLE_NATIVE)
  add_compile_options(-march=native)
endif()
if(WHIPPLE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of study and scenario inputs
find_package(CLI11 CONFIG QUIET)
if(WHIPPLE_OPENMP)
  find_package(OpenMP REQUIRED)
endif()

# Code version recorded in every run result and report (provenance), and by
# which a study decides whether a stored result is this code's
# (docs/studies.md "Runs already computed"): `git describe` at every build,
# not only at configure time.
set(WHIPPLE_GIT_VERSION_ARGS -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DIN=${CMAKE_SOURCE_DIR}/cmake/git_version.cpp.in
    -DOUT=${CMAKE_BINARY_DIR}/generated/git_version.cpp)
execute_process(COMMAND ${CMAKE_COMMAND} ${WHIPPLE_GIT_VERSION_ARGS} -P ${CMAKE_SOURCE_DIR}/cmake/git_version.cmake)
add_custom_target(whipple_git_version
                  COMMAND ${CMAKE_COMMAND} ${WHIPPLE_GIT_VERSION_ARGS} -P ${CMAKE_SOURCE_DIR}/cmake/git_version.cmake
                  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/git_version.cpp
                  COMMENT "git version")

function(whipple_glob out dir)
  file(GLOB_RECURSE _src CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${dir}/*.cpp)
  set(${out} ${_src} PARENT_SCOPE)
endfunction()

# --- solver: the SPH engine (no YAML, SQL or CLI in it) ---------------------
whipple_glob(SOLVER_SRC solver)
add_library(whipple_solver STATIC ${SOLVER_SRC} ${CMAKE_BINARY_DIR}/generated/git_version.cpp)
add_dependencies(whipple_solver whipple_git_version)
target_include_directories(whipple_solver PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(whipple_solver PUBLIC Eigen3::Eigen)
target_compile_definitions(whipple_solver PUBLIC WHIPPLE_VERSION="${PROJECT_VERSION}")
if(WHIPPLE_OPENMP)
  target_link_libraries(whipple_solver PUBLIC OpenMP::OpenMP_CXX)
endif()

# --- db: the SQLite store, the only place with SQL --------------------------
whipple_glob(DB_SRC db)
if(DB_SRC)
  add_library(whipple_db STATIC ${DB_SRC})
  target_include_directories(whipple_db PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(whipple_db PUBLIC SQLite::SQLite3)
else()
  add_library(whipple_db INTERFACE)
endif()

# --- reports: gnuplot charts and report assembly ----------------------------
whipple_glob(REPORTS_SRC reports)
if(REPORTS_SRC)
  add_library(whipple_reports STATIC ${REPORTS_SRC})
  target_include_directories(whipple_reports PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(whipple_reports PUBLIC whipple_db)
else()
  add_library(whipple_reports INTERFACE)
endif()

# --- study: scenario and study input, orchestration, the CLI ----------------
whipple_glob(STUDY_SRC study)
list(FILTER STUDY_SRC EXCLUDE REGEX ".*/study/cli/main\\.cpp$")
add_library(whipple_study STATIC ${STUDY_SRC})
target_include_directories(whipple_study PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(whipple_study PUBLIC whipple_solver whipple_db whipple_reports yaml-cpp OpenSSL::Crypto)
if(TARGET CLI11::CLI11)
  target_link_libraries(whipple_study PUBLIC CLI11::CLI11)
endif()
target_compile_definitions(whipple_study PUBLIC
  WHIPPLE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(whipple study/cli/main.cpp)
target_link_libraries(whipple PRIVATE whipple_study)

# --- tests ------------------------------------------------------------------
if(WHIPPLE_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # One executable per test file, so each file builds and runs on its own.
  foreach(suite unit verification integration slow)
    file(GLOB_RECURSE _tests CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/${suite}/*.cpp)
    foreach(_file ${_tests})
      get_filename_component(_stem ${_file} NAME_WE)
      set(_target test_${suite}_${_stem})
      add_executable(${_target} ${_file})
      target_link_libraries(${_target} PRIVATE whipple_study GTest::gtest_main)
      target_include_directories(${_target} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
      target_compile_definitions(${_target} PRIVATE
        WHIPPLE_BINARY="$<TARGET_FILE:whipple>"
        WHIPPLE_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
      add_dependencies(${_target} whipple)
      if(NOT suite STREQUAL "slow" OR WHIPPLE_SLOW_TESTS)
        # One OpenMP thread per test: ctest runs tests side by side, and
        # oversubscribed OpenMP threads spin against each other.
        gtest_discover_tests(${_target} PROPERTIES LABELS ${suite} ENVIRONMENT OMP_NUM_THREADS=1
          DISCOVERY_TIMEOUT 60)
      endif()
    endforeach()
  endforeach()
endif()

# --- benchmarks (measure; never part of ctest) ------------------------------
if(WHIPPLE_BENCHMARKS)
  find_package(benchmark QUIET)
  file(GLOB _bench CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cpp)
  if(benchmark_FOUND AND _bench)
    add_executable(whipple_bench ${_bench})
    target_link_libraries(whipple_bench PRIVATE whipple_study benchmark::benchmark)
  endif()
endif()
