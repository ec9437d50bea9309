# Fuzz targets (docs/fuzzing.md): the model-file parser, the aircraft-file
# parser, the expression parser with the tape compiler and the reader of
# saved runs (--start FILE:LABEL), built with
# clang's libFuzzer, AddressSanitizer and UndefinedBehaviorSanitizer. A
# project of its own (the main build uses GCC):
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++
#   cmake --build build-fuzz -j2
# fuzz/run.sh configures, builds and runs them for a bounded time.
cmake_minimum_required(VERSION 3.25)
project(bifctl_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(fmt REQUIRED)

set(BIFCTL_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
# The parsers and what they need; the F-16 data are left out (an empty
# table list: the built-in F-16 models are not fuzzed).
set(FUZZ_SOURCES
  limits/paths.cpp limits/utf8.cpp
  model/errors.cpp model/expression.cpp model/input_file.cpp model/input_files.cpp model/model.cpp
  model/source_text.cpp model/tape.cpp model/text_model.cpp model/toml_guard.cpp
  model/values.cpp
  aircraft/aircraft_build_ups.cpp aircraft/aircraft_document.cpp aircraft/aircraft_file.cpp
  aircraft/aircraft_loader.cpp aircraft/csv_grid.cpp aircraft/f16.cpp
  aircraft/mass_properties.cpp aircraft/table.cpp aircraft/units.cpp
  io/saved_point.cpp cycles/cycle_events.cpp cycles/floquet.cpp linalg/spectrum.cpp)
list(TRANSFORM FUZZ_SOURCES PREPEND ${BIFCTL_ROOT}/src/)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/generated/f16_data.inc "")

set(SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
# toml++ compiled once (toml_implementation.cpp) and fmt from its shared
# library: the build takes half the time of header-only (the main build
# uses both header-only to link bifctl statically).
add_library(fuzz_bifctl STATIC ${FUZZ_SOURCES} toml_implementation.cpp)
target_include_directories(fuzz_bifctl PUBLIC ${BIFCTL_ROOT}/include
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(fuzz_bifctl PUBLIC Eigen3::Eigen fmt::fmt)
target_compile_definitions(fuzz_bifctl PRIVATE TOML_HEADER_ONLY=0)
target_compile_options(fuzz_bifctl PUBLIC -O1 -g1 ${SANITIZERS} -fsanitize=fuzzer-no-link)
# In batches, as the main build with BIFCTL_UNITY_BUILD (apart: f16.cpp,
# whose enumerators share names with aircraft_definition.hpp's, and toml++'s
# implementation, which must see toml.h first).
set_target_properties(fuzz_bifctl PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
set_source_files_properties(${BIFCTL_ROOT}/src/aircraft/f16.cpp toml_implementation.cpp
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_link_options(fuzz_bifctl PUBLIC ${SANITIZERS})

find_package(nlohmann_json REQUIRED)
target_link_libraries(fuzz_bifctl PUBLIC nlohmann_json::nlohmann_json)

foreach(target model_file aircraft_file expression saved_run)
  add_executable(${target}_fuzzer ${target}_fuzzer.cpp)
  target_link_libraries(${target}_fuzzer PRIVATE fuzz_bifctl)
  target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
endforeach()
