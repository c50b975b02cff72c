cmake_minimum_required(VERSION 3.25)
# C is needed by VTK's MPI target (viewer); the engine itself is C++ only.
project(granmix VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GRANMIX_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GRANMIX_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(GRANMIX_WITH_VIEWER "Build viewer/ (VTK 9.1, OSMesa): granmix render, figures and export" ON)

if(GRANMIX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for our own targets only.
add_library(granmix_warnings INTERFACE)
target_compile_options(granmix_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

# Testing on before the subdirectories: each then gets its (empty) test file,
# and the tests are all in tests/.
if(GRANMIX_BUILD_TESTS)
  enable_testing()
endif()
add_subdirectory(engine)
if(GRANMIX_WITH_VIEWER)
  add_subdirectory(viewer)
endif()
add_subdirectory(src)
if(GRANMIX_BUILD_TESTS)
  add_subdirectory(tests)
endif()
