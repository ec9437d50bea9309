cmake_minimum_required(VERSION 3.25)
project(bifctl VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BIFCTL_BUILD_TESTS "Build the tests" ON)
option(BIFCTL_BUILD_BENCHMARKS "Build the benchmarks" ON)
# bifctl is built where it runs (scripts/bootstrap.sh), so by default it uses
# the vector instructions of that processor (AVX2 for the collocation
# kernels; not AVX-512, whose Eigen paths GCC 12 warns about and which buys
# nothing at these small sizes); OFF gives a portable x86-64 build.
option(BIFCTL_NATIVE "Optimise for the processor of the building machine" ON)

# AddressSanitizer and UndefinedBehaviorSanitizer on everything, for a
# second build of the test suite (scripts/bootstrap.sh test runs one beside
# the normal build): any finding stops the process with an error
# (-fno-sanitize-recover=all), so that the test fails. -O1 with line tables:
# readable reports, and half the compile time of -O3. The executable is
# then linked dynamically (the sanitizers' runtimes are shared libraries)
# and keeps malloc's heap as it is (huge_page_heap.cpp).
option(BIFCTL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(BIFCTL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -O1 -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

include(CheckCXXCompilerFlag)
if(BIFCTL_NATIVE)
  check_cxx_compiler_flag(-march=native BIFCTL_HAS_MARCH_NATIVE)
  if(BIFCTL_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
    check_cxx_compiler_flag(-mno-avx512f BIFCTL_HAS_NO_AVX512)
    if(BIFCTL_HAS_NO_AVX512)
      add_compile_options(-mno-avx512f)
    endif()
  endif()
endif()
# No multiply-add is fused behind the code's back (GCC does by default in C++
# where the processor has them), so that one evaluation rounds the same on
# every path: vector-mode Jacobians equal the per-column dual passes to the
# bit. The condensation kernels fuse explicitly (std::fma).
add_compile_options(-ffp-contract=off)
# Math functions never report through errno here, so the compiler may inline
# sqrt and merge sin and cos of one argument into one sincos call.
add_compile_options(-fno-math-errno)
# Every function in its own section, so that the linker drops the unused
# ones (--gc-sections below): a smaller executable touches fewer pages of
# code, and each first touch of a page is a page fault (8.7 against 10.6 MB,
# 14 faults fewer on a periodic-orbit run).
add_compile_options(-ffunction-sections -fdata-sections)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
find_package(Boost 1.81 REQUIRED)

# The built-in models' model files, compiled in: closed-loop models derived
# from a built-in model are written from this text.
set(BIFCTL_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(BIFCTL_BUILTIN_TEXT "")
foreach(name hp115 lorenz brusselator)
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/models/${name}.toml text)
  string(APPEND BIFCTL_BUILTIN_TEXT
    "    {\"${name}\", R\"bifctl_toml(${text})bifctl_toml\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
               ${CMAKE_CURRENT_SOURCE_DIR}/models/${name}.toml)
endforeach()
file(WRITE ${BIFCTL_GENERATED}/builtin_model_text.inc.tmp "${BIFCTL_BUILTIN_TEXT}")
configure_file(${BIFCTL_GENERATED}/builtin_model_text.inc.tmp
               ${BIFCTL_GENERATED}/builtin_model_text.inc COPYONLY)

# The F-16 data tables (shared/data/f16 beside the repository), compiled in
# for the built-in F-16 models; without them the build still works and the
# F-16 models report that their data is missing.
set(BIFCTL_F16_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../shared/data/f16
    CACHE PATH "directory of the F-16 CSV tables")
set(BIFCTL_F16_TEXT "")
foreach(name cx cz cm cl cn dlda dldr dnda dndr damp thrust_idle thrust_mil thrust_max)
  if(EXISTS ${BIFCTL_F16_DATA_DIR}/${name}.csv)
    file(READ ${BIFCTL_F16_DATA_DIR}/${name}.csv text)
    string(APPEND BIFCTL_F16_TEXT "    {\"${name}\", R\"bifctl_csv(${text})bifctl_csv\"},\n")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
                 ${BIFCTL_F16_DATA_DIR}/${name}.csv)
  else()
    message(STATUS "F-16 data ${BIFCTL_F16_DATA_DIR}/${name}.csv not found: f16 models disabled")
  endif()
endforeach()
file(WRITE ${BIFCTL_GENERATED}/f16_data.inc.tmp "${BIFCTL_F16_TEXT}")
configure_file(${BIFCTL_GENERATED}/f16_data.inc.tmp ${BIFCTL_GENERATED}/f16_data.inc COPYONLY)

# The charting library of the HTML reports (plotly.js from the npm registry,
# installed into web/node_modules by `npm ci --prefix web`, which
# scripts/bootstrap.sh runs), compiled into the binary so that the reports
# open offline.
# The cartesian bundle (scatter, heatmap, ...): a third of the full bundle's
# size, and pages open twice as fast.
set(BIFCTL_PLOTLY_JS "" CACHE FILEPATH "plotly.js bundle embedded into the HTML reports (default: web/node_modules)")
set(plotly_js ${BIFCTL_PLOTLY_JS})
if(NOT plotly_js)
  set(plotly_js ${CMAKE_CURRENT_SOURCE_DIR}/web/node_modules/plotly.js-cartesian-dist-min/plotly-cartesian.min.js)
endif()
if(NOT EXISTS ${plotly_js})
  message(FATAL_ERROR "${plotly_js} not found: the HTML reports embed it. Install it with "
                      "`npm ci --prefix ${CMAKE_CURRENT_SOURCE_DIR}/web` (bash scripts/bootstrap.sh "
                      "main does this), or point -DBIFCTL_PLOTLY_JS=... at a plotly.js bundle.")
endif()
get_filename_component(plotly_dir ${plotly_js} DIRECTORY)
set(BIFCTL_PLOTLY_VERSION "unknown")
if(EXISTS ${plotly_dir}/package.json)
  file(READ ${plotly_dir}/package.json plotly_package)
  string(JSON BIFCTL_PLOTLY_VERSION ERROR_VARIABLE plotly_json_error GET "${plotly_package}" version)
endif()
add_custom_command(
  OUTPUT ${BIFCTL_GENERATED}/plotly_js.cpp
  COMMAND ${CMAKE_COMMAND} -DINPUT=${plotly_js} -DOUTPUT=${BIFCTL_GENERATED}/plotly_js.cpp
          -DVERSION=${BIFCTL_PLOTLY_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedPlotly.cmake
  DEPENDS ${plotly_js} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/EmbedPlotly.cmake
  COMMENT "Embedding plotly.js ${BIFCTL_PLOTLY_VERSION} for the HTML reports")

file(GLOB_RECURSE BIFCTL_SOURCES CONFIGURE_DEPENDS src/*.cpp)
list(FILTER BIFCTL_SOURCES EXCLUDE REGEX ".*/src/cli/main\\.cpp$")
# Developers may leave out modules under construction, e.g. -DBIFCTL_SKIP_MODULES=cycles.
set(BIFCTL_SKIP_MODULES "" CACHE STRING "src/ subfolders to leave out of the build")
foreach(module ${BIFCTL_SKIP_MODULES})
  list(FILTER BIFCTL_SOURCES EXCLUDE REGEX ".*/src/${module}/.*")
endforeach()
# Under the sanitizers the library is shared: the instrumented static
# library is 390 MB and each of the 75 test programs took 11 s to link
# against it (1 s in the release build), 7 of the 50 minutes of CI.
if(BIFCTL_SANITIZE)
  set(BIFCTL_LIBRARY_TYPE SHARED)
else()
  set(BIFCTL_LIBRARY_TYPE STATIC)
endif()
add_library(bifctl_lib ${BIFCTL_LIBRARY_TYPE} ${BIFCTL_SOURCES} ${BIFCTL_GENERATED}/plotly_js.cpp)
set_target_properties(bifctl_lib PROPERTIES OUTPUT_NAME bifctl)
# The library compiled as batches of its sources ("unity" files): the
# headers and the template code they instantiate (Eigen above all) are
# compiled once a batch instead of once a file, a third less compile time
# (measured on src/cycles under the sanitizers: 323 against 514 CPU s).
# scripts/bootstrap.sh turns it on; an edit then recompiles its batch.
option(BIFCTL_UNITY_BUILD "Compile the library in batches of sources (faster full builds)" OFF)
if(BIFCTL_UNITY_BUILD)
  set_target_properties(bifctl_lib PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  # A source included into a batch counts as a header to GCC, which then
  # warns about its classes with members of its own anonymous namespace.
  target_compile_options(bifctl_lib PRIVATE -Wno-subobject-linkage)
  # Apart: f16.cpp, whose enumerators share names with those of
  # aircraft_definition.hpp; the generated chart library (one large
  # string); toml++'s implementation, which must see toml.h first.
  set_source_files_properties(src/aircraft/f16.cpp ${BIFCTL_GENERATED}/plotly_js.cpp
                              cmake/toml_implementation.cpp
                              PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()
target_include_directories(bifctl_lib PUBLIC include PRIVATE ${BIFCTL_GENERATED})
# fmt comes from its shared library and toml++ is compiled once
# (cmake/toml_implementation.cpp) instead of in every file that includes
# them: header-only, each costs every such file about 5 s of compile time.
# Only a static executable (BIFCTL_STATIC, below) needs them header-only,
# since Debian ships them as shared libraries only.
option(BIFCTL_STATIC "Link the bifctl executable statically (fmt, toml++ header-only)" OFF)
if(BIFCTL_SANITIZE)
  set(BIFCTL_STATIC OFF)
endif()
if(BIFCTL_STATIC)
  target_link_libraries(bifctl_lib PUBLIC Eigen3::Eigen fmt::fmt-header-only
                        nlohmann_json::nlohmann_json
                        PRIVATE CLI11::CLI11 Boost::headers)
  target_compile_definitions(bifctl_lib PRIVATE TOML_HEADER_ONLY=1)
else()
  target_link_libraries(bifctl_lib PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json
                        PRIVATE CLI11::CLI11 Boost::headers)
  target_sources(bifctl_lib PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cmake/toml_implementation.cpp)
  target_compile_definitions(bifctl_lib PUBLIC TOML_HEADER_ONLY=0)
endif()
# The headers that most files include, parsed once (half the compile time
# of a file that includes them is their parsing).
option(BIFCTL_PRECOMPILED_HEADERS "Precompile the common headers" ON)
if(BIFCTL_PRECOMPILED_HEADERS)
  target_precompile_headers(bifctl_lib PRIVATE
    <algorithm> <cmath> <complex> <functional> <map> <memory> <optional> <string>
    <vector> <Eigen/Dense> <fmt/format.h> <nlohmann/json.hpp>)
endif()
target_compile_options(bifctl_lib PRIVATE -Wall -Wextra)
# For the tests and benchmarks (they find the model files by it); INTERFACE,
# so that the library's own objects do not depend on where the tree is.
target_compile_definitions(bifctl_lib INTERFACE
  BIFCTL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(bifctl src/cli/main.cpp)
target_link_libraries(bifctl PRIVATE bifctl_lib CLI11::CLI11)
target_link_options(bifctl PRIVATE -Wl,--gc-sections)
# The functions a periodic-orbit run and the main job execute first in the
# executable, in one stretch (scripts/hot_functions.txt, written by
# scripts/hot_functions.sh), instead of spread over its 8 MB: fewer pages of
# code to fault in (95 against 112 faults on the HP115 orbit benchmark, about
# 1 ms). Needs lld (Debian package lld); without it the linker's own order.
option(BIFCTL_ORDER_FUNCTIONS "Link bifctl with its hot functions first (lld)" ON)
set(BIFCTL_HOT_FUNCTIONS ${CMAKE_CURRENT_SOURCE_DIR}/scripts/hot_functions.txt)
if(BIFCTL_ORDER_FUNCTIONS AND EXISTS ${BIFCTL_HOT_FUNCTIONS})
  include(CheckLinkerFlag)
  check_linker_flag(CXX -fuse-ld=lld BIFCTL_HAS_LLD)
  if(BIFCTL_HAS_LLD)
    target_link_options(bifctl PRIVATE -fuse-ld=lld
                        -Wl,--symbol-ordering-file=${BIFCTL_HOT_FUNCTIONS}
                        -Wl,--no-warn-symbol-ordering)
    set_target_properties(bifctl PROPERTIES LINK_DEPENDS ${BIFCTL_HOT_FUNCTIONS})
  endif()
endif()
# A static executable starts in about half the time of one that loads
# libstdc++ at run time (1.4 against 2.9 ms for hello world here): worth it
# only for runs of a few milliseconds, so OFF by default (option above).
if(BIFCTL_STATIC)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_LINK_OPTIONS -static)
  check_cxx_source_compiles("#include <iostream>\nint main() { std::cout << 1; }"
                            BIFCTL_CAN_LINK_STATIC)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(BIFCTL_CAN_LINK_STATIC)
    target_link_options(bifctl PRIVATE -static)
  endif()
endif()

if(BIFCTL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BIFCTL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
