cmake_minimum_required(VERSION 3.22)
project(handforge VERSION 0.1.0 LANGUAGES CXX)

# Release by default: generation and fitting are throughput-bound.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# ccache, when present, shares object files between build trees (developers keep several).
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(HANDFORGE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HANDFORGE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(HANDFORGE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(HANDFORGE_UNITY "Compile each target as batches of its sources (unity build)" ON)
# libFuzzer harnesses (fuzz/, docs/reliability.md): clang only; every library gets the fuzzer's
# coverage instrumentation, only the harness executables link libFuzzer's main, so one sanitized
# build tree serves both the sanitizer test run and the fuzzers.
option(HANDFORGE_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang, with HANDFORGE_SANITIZE)" OFF)

# Most of a translation unit's compile time is instantiating and optimising the same json, Eigen,
# CLI11 and GoogleTest templates that every other unit instantiates too: six apps/ files took 101 s
# one by one and 27.5 s as one unit. CMake's default batches of 8 keep both cores busy and a one-file
# edit cheap.
# Names in anonymous namespaces must therefore be unique within a module (tests/ included).
if(HANDFORGE_UNITY)
  set(CMAKE_UNITY_BUILD ON)
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wno-unused-parameter)
if(HANDFORGE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HANDFORGE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT HANDFORGE_SANITIZE)
    message(FATAL_ERROR "HANDFORGE_FUZZ needs clang (CXX=clang++) and HANDFORGE_SANITIZE=ON (scripts/build.sh fuzz)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Every dependency is a Debian package (docs/design.md, scripts/install-deps.sh).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(assimp REQUIRED)
find_package(CGAL REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)  # NYU joint_data.mat (generator/formats)
find_package(ZLIB REQUIRED)  # compressed arrays in a MAT-file (generator/formats/mat_file_structure.h)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)  # the generator's PNGs (render/image/png_encoder.h)

# One library target per module folder; sources are every .cpp below it (docs/design.md).
function(handforge_module name)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  add_library(handforge_${name} STATIC ${sources})
  add_library(handforge::${name} ALIAS handforge_${name})
  target_include_directories(handforge_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(handforge_${name} ${ARGN})
endfunction()

configure_file(core/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/handforge/version.h @ONLY)

# The ground floor (docs/design.md): errors, units, atomic files, progress, seeds, running
# statistics; every module may use it, it uses no module.
find_package(Threads REQUIRED)
handforge_module(core PUBLIC nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(handforge_core PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
# The bundled data of a binary that was never installed: this checkout's assets/ (core/data_dir.h).
set_source_files_properties(core/data_dir.cpp PROPERTIES COMPILE_DEFINITIONS
  "HANDFORGE_SOURCE_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}\";HANDFORGE_BUILD_DIR=\"${CMAKE_CURRENT_BINARY_DIR}\"")

handforge_module(render
  PUBLIC handforge::core Eigen3::Eigen TBB::tbb ${OpenCV_LIBS}
  PRIVATE assimp::assimp CGAL::CGAL embree OpenImageIO::OpenImageIO PkgConfig::LIBDEFLATE)
target_include_directories(handforge_render PUBLIC ${OpenCV_INCLUDE_DIRS})

# Dependencies point one way: core <- render <- generator <- {annotator, estimator} <- apps
# (docs/design.md; tests/core/layering_test.cpp checks every include).
handforge_module(generator PUBLIC handforge::render PRIVATE OpenImageIO::OpenImageIO PkgConfig::MATIO ZLIB::ZLIB)
handforge_module(estimator PUBLIC handforge::generator PRIVATE OpenImageIO::OpenImageIO)
handforge_module(annotator PUBLIC handforge::generator PRIVATE OpenImageIO::OpenImageIO)
# The annotator's browser UI (annotator/web): Debian's cpp-httplib (a shared library; its pkg-config
# flags carry the feature macros the library was built with) and the static page, embedded into the
# binary at build time so the server works from any folder and offline.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(handforge_annotator PUBLIC PkgConfig::HTTPLIB)
file(GLOB web_static CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/annotator/web/static/*)
set(web_static_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/web_static_assets.cpp)
add_custom_command(
  OUTPUT ${web_static_cpp}
  COMMAND ${CMAKE_COMMAND} -DSTATIC_DIR=${CMAKE_CURRENT_SOURCE_DIR}/annotator/web/static -DOUT=${web_static_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/annotator/web/embed_static.cmake
  DEPENDS ${web_static} ${CMAKE_CURRENT_SOURCE_DIR}/annotator/web/embed_static.cmake
  COMMENT "Embedding the annotator's web page")
target_sources(handforge_annotator PRIVATE ${web_static_cpp})
set_source_files_properties(${web_static_cpp} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# Live depth sensors and .oni recordings through OpenNI2 (`handforge run --source openni2|oni:FILE`);
# optional: on when libopenni2-dev is found, and the rest of handforge builds without it.
find_path(OPENNI2_INCLUDE_DIR OpenNI.h PATH_SUFFIXES openni2)
find_library(OPENNI2_LIBRARY OpenNI2)
if(OPENNI2_INCLUDE_DIR AND OPENNI2_LIBRARY)
  set(handforge_openni2_default ON)
else()
  set(handforge_openni2_default OFF)
endif()
option(HANDFORGE_OPENNI2 "Build the OpenNI2 live sources (needs libopenni2-dev)" ${handforge_openni2_default})
if(HANDFORGE_OPENNI2)
  if(NOT (OPENNI2_INCLUDE_DIR AND OPENNI2_LIBRARY))
    message(FATAL_ERROR "HANDFORGE_OPENNI2=ON but OpenNI.h / libOpenNI2 not found (install libopenni2-dev)")
  endif()
  target_include_directories(handforge_estimator PRIVATE ${OPENNI2_INCLUDE_DIR})
  target_link_libraries(handforge_estimator PRIVATE ${OPENNI2_LIBRARY})
  target_compile_definitions(handforge_estimator PRIVATE HANDFORGE_HAS_OPENNI2)
endif()

file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cpp)
add_executable(handforge ${app_sources})
target_link_libraries(handforge PRIVATE handforge::annotator handforge::estimator handforge::generator handforge::render CLI11::CLI11 spdlog::spdlog)
# `cmake --install` layout and the Debian package (docs/design.md §1 "Installed layout").
include(cmake/install.cmake)

if(HANDFORGE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HANDFORGE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(HANDFORGE_FUZZ)
  add_subdirectory(fuzz)
endif()
