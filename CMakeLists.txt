cmake_minimum_required(VERSION 3.20)
project(Lamina VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(LAMINA_WERROR "Treat warnings as errors (CI)" OFF)
option(LAMINA_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(LAMINA_BUILD_TESTS "Build the tests" ON)
option(LAMINA_BUILD_BENCHMARKS "Build the benchmarks" ON)

include(GNUInstallDirs)
include(cmake/LaminaDependencies.cmake)
include(cmake/LaminaWarnings.cmake)

add_subdirectory(src)
add_subdirectory(apps)

if(LAMINA_BUILD_TESTS)
  enable_testing()
  include(cmake/LaminaTesting.cmake)
  add_subdirectory(tests)
endif()
if(LAMINA_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

include(cmake/LaminaInstall.cmake)
