cmake_minimum_required(VERSION 3.25)
# C is required: VTK's HDF5 look-up runs a C try_compile.
project(NeedleSteer VERSION 0.1.0 DESCRIPTION "Inverse-FE guided robotic needle insertion" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

# Engine-only builds configure in seconds (no Qt/VTK/ITK look-up): used while working on the engine.
option(NEEDLESTEER_ENGINE_ONLY "Build only the engine, its CLI-free tests and benchmarks" OFF)
option(NEEDLESTEER_BUILD_TESTS "Build the test suite" ON)
option(NEEDLESTEER_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(NEEDLESTEER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(NeedleSteerCompiler)
include(NeedleSteerDependencies)

add_subdirectory(engine)
if(NOT NEEDLESTEER_ENGINE_ONLY)
  add_subdirectory(io)
  add_subdirectory(ui)
  add_subdirectory(app)
endif()

if(NEEDLESTEER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
