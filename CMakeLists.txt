cmake_minimum_required(VERSION 3.25)
project(ambstudio VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AMBSTUDIO_ENGINE_ONLY "Build only the engine and its tests (no Qt), e.g. for the sanitizer job" OFF)
option(AMBSTUDIO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AMBSTUDIO_BENCHMARKS "Build the Google Benchmark targets in tests/bench" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

if(AMBSTUDIO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra)

enable_testing()

add_subdirectory(engine)
if(NOT AMBSTUDIO_ENGINE_ONLY)
  add_subdirectory(widgets)
  add_subdirectory(app)
endif()
add_subdirectory(tests)
if(NOT AMBSTUDIO_ENGINE_ONLY)
  add_subdirectory(packaging)
endif()
