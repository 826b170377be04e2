# oobleck: dense frictional suspensions in simple shear (Seto, Mari, Morris & Denn 2013).
cmake_minimum_required(VERSION 3.25)
project(oobleck VERSION 0.1.0 LANGUAGES C CXX)  # C is required by SUNDIALS' find_dependency(OpenMP)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OOBLECK_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(OOBLECK_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OOBLECK_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(OOBLECK_FUZZ "Also build the libFuzzer harnesses of tests/fuzz (with OOBLECK_SANITIZE, clang)" OFF)

find_package(SUNDIALS 6.4 REQUIRED CONFIG
  COMPONENTS cvode ida kinsol nvecserial sunmatrixsparse sunlinsolklu sunlinsolpcg sunlinsolspgmr)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 REQUIRED CONFIG)
find_package(tomlplusplus REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS C CXX)

# SuiteSparse 5.12 ships no CMake config on Debian 12: find the pieces by hand.
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(lib cholmod umfpack klu amd colamd camd ccolamd btf suitesparseconfig)
  find_library(SUITESPARSE_${lib}_LIBRARY ${lib} REQUIRED)
  list(APPEND SUITESPARSE_LIBRARIES ${SUITESPARSE_${lib}_LIBRARY})
endforeach()
add_library(oobleck_suitesparse INTERFACE)
target_include_directories(oobleck_suitesparse SYSTEM INTERFACE ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(oobleck_suitesparse INTERFACE ${SUITESPARSE_LIBRARIES})

add_library(oobleck_warnings INTERFACE)
target_compile_options(oobleck_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(OOBLECK_SANITIZE)
  # Undefined behaviour aborts (no recovery): a test fails, and the fuzzer sees a crash.
  target_compile_options(oobleck_warnings INTERFACE -fsanitize=address,undefined
                         -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(oobleck_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(OOBLECK_FUZZ AND NOT (OOBLECK_SANITIZE AND CMAKE_CXX_COMPILER_ID MATCHES "Clang"))
  message(FATAL_ERROR "OOBLECK_FUZZ needs clang (libFuzzer) and OOBLECK_SANITIZE: use the 'sanitize' preset")
endif()

# The physics and numerics library: everything but main().
file(GLOB_RECURSE OOBLECK_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER OOBLECK_SOURCES EXCLUDE REGEX ".*/src/cli/main\\.cpp$")
add_library(oobleck_core STATIC ${OOBLECK_SOURCES})
target_include_directories(oobleck_core PUBLIC include)
target_compile_definitions(oobleck_core PUBLIC OOBLECK_VERSION="${PROJECT_VERSION}")
target_link_libraries(oobleck_core
  PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json oobleck_suitesparse
         SUNDIALS::cvode SUNDIALS::ida SUNDIALS::kinsol SUNDIALS::nvecserial
         SUNDIALS::sunmatrixsparse SUNDIALS::sunlinsolklu
         ${HDF5_C_LIBRARIES} tomlplusplus::tomlplusplus CLI11::CLI11 OpenMP::OpenMP_CXX
  PRIVATE oobleck_warnings)
target_include_directories(oobleck_core SYSTEM PUBLIC ${HDF5_C_INCLUDE_DIRS})
if(OOBLECK_FUZZ)
  # Coverage for the fuzzer where the harnesses read and write (io/, run/, sweep/, study/, cli/, util/), so that the one
  # sanitizer tree serves the tests and the fuzzer: the physics layers' hot loops stay uninstrumented.
  set(OOBLECK_FUZZED_SOURCES ${OOBLECK_SOURCES})
  list(FILTER OOBLECK_FUZZED_SOURCES INCLUDE REGEX ".*/src/(io|run|sweep|study|cli|util)/.*")
  set_source_files_properties(${OOBLECK_FUZZED_SOURCES} PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endif()

# Provenance (src/util/build_info.cpp): the commit, build type and compiler are written at
# every build into one small generated header that only build_info.cpp includes, rewritten only
# when they change, so a commit recompiles that one file and leaves every other cached.
set(OOBLECK_BUILD_INFO_HEADER ${CMAKE_BINARY_DIR}/generated/oobleck_build_commit.hpp)
add_custom_target(oobleck_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${OOBLECK_BUILD_INFO_HEADER}
          -DBUILD_TYPE=$<IF:$<BOOL:${CMAKE_BUILD_TYPE}>,${CMAKE_BUILD_TYPE},$<CONFIG>>
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          -P ${CMAKE_SOURCE_DIR}/cmake/build_commit.cmake
  BYPRODUCTS ${OOBLECK_BUILD_INFO_HEADER}
  COMMENT "Describing the source commit")
add_dependencies(oobleck_core oobleck_build_commit)
set_source_files_properties(src/util/build_info.cpp PROPERTIES INCLUDE_DIRECTORIES ${CMAKE_BINARY_DIR}/generated)

add_executable(oobleck src/cli/main.cpp)
target_link_libraries(oobleck PRIVATE oobleck_core oobleck_warnings)
install(TARGETS oobleck RUNTIME DESTINATION bin)

if(OOBLECK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(OOBLECK_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(OOBLECK_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
