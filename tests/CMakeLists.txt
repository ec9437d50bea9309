find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB BIFCTL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
set(BIFCTL_TEST_PCH_OWNER "")
foreach(test_source ${BIFCTL_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  target_link_libraries(${test_name} PRIVATE bifctl_lib GTest::gtest_main)
  # GoogleTest, Eigen and fmt parsed once for all the tests: the first test
  # owns the precompiled header, the others reuse it (same flags).
  if(BIFCTL_PRECOMPILED_HEADERS)
    if(BIFCTL_TEST_PCH_OWNER STREQUAL "")
      set(BIFCTL_TEST_PCH_OWNER ${test_name})
      target_precompile_headers(${test_name} PRIVATE
        <gtest/gtest.h> <cmath> <string> <vector> <Eigen/Dense> <fmt/format.h>
        <nlohmann/json.hpp>)
    else()
      target_precompile_headers(${test_name} REUSE_FROM ${BIFCTL_TEST_PCH_OWNER})
    endif()
  endif()
  # Under the sanitizers the library is optimised (-O1) and the tests'
  # own code is not: it is glue, and optimising instrumented code is most
  # of the time of that build.
  if(BIFCTL_SANITIZE)
    target_compile_options(${test_name} PRIVATE -O0)
  endif()
  target_compile_definitions(${test_name} PRIVATE
    BIFCTL_BINARY="$<TARGET_FILE:bifctl>")
  add_dependencies(${test_name} bifctl)
  if(test_name STREQUAL "corpus_test")
    # The corpus cases are the directories of tests/corpus/ found when ctest
    # runs (a case added needs no rebuild).
    gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)
  else()
    gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()
