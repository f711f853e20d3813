# Helpers shared by every module's CMakeLists.txt.
#
# nf_add_module(NAME <name> DEPS <targets...>)
#   Builds library nfdrive_<name> (alias nfdrive::<name>) from <name>/src/*.cc, with public headers in
#   <name>/include (included as <nf/<name>/x.h>); installed and exported by cmake/NfdrivePackage.cmake.
#
# nf_add_test_suite(NAME <name> DEPS <targets...>)
#   Builds one GoogleTest binary <name>_tests from tests/<name>/*_test.cc and registers every test case
#   with CTest (gtest_discover_tests), or, with NFDRIVE_TEST_SHARDS = K > 0, K CTest tests
#   <name>_tests.shard<i> that each run one gtest shard of the binary (GTEST_TOTAL_SHARDS /
#   GTEST_SHARD_INDEX): one process per shard instead of per case, for builds whose processes are slow to
#   start (the sanitizers'). Tests run with the source root as working directory, and the environment
#   variable NFDRIVE_SOURCE_DIR / NFDRIVE_BINARY_DIR set.
#
# nf_add_benchmark(NAME <name> SOURCES <files> DEPS <targets...>)
#   Builds a Google Benchmark program (not run by CTest: performance lives in benchmarks).

function(nf_add_module)
  cmake_parse_arguments(ARG "" "NAME" "DEPS" ${ARGN})
  file(GLOB_RECURSE _srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc")
  add_library(nfdrive_${ARG_NAME} STATIC ${_srcs})
  add_library(nfdrive::${ARG_NAME} ALIAS nfdrive_${ARG_NAME})
  target_include_directories(nfdrive_${ARG_NAME} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # nfdrive_flags (warnings, -march) are for building the project only; the installed targets carry the
  # target flags instead (cmake/NfdrivePackage.cmake).
  target_link_libraries(nfdrive_${ARG_NAME} PUBLIC ${ARG_DEPS} PRIVATE $<BUILD_INTERFACE:nfdrive_flags>)
  set_target_properties(nfdrive_${ARG_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${ARG_NAME})
endfunction()

function(nf_add_test_suite)
  cmake_parse_arguments(ARG "" "NAME" "DEPS" ${ARGN})
  file(GLOB_RECURSE _srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc")
  if(NOT _srcs)
    return()
  endif()
  add_executable(${ARG_NAME}_tests ${_srcs})
  target_link_libraries(${ARG_NAME}_tests PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main GTest::gmock
                                                  nfdrive_flags)
  target_include_directories(${ARG_NAME}_tests PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  target_compile_definitions(${ARG_NAME}_tests PRIVATE NFDRIVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                       NFDRIVE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(_env "NFDRIVE_SOURCE_DIR=${PROJECT_SOURCE_DIR};NFDRIVE_BINARY_DIR=${PROJECT_BINARY_DIR}")
  if(NFDRIVE_TEST_SHARDS GREATER 0)
    math(EXPR _last "${NFDRIVE_TEST_SHARDS} - 1")
    foreach(_shard RANGE ${_last})
      add_test(NAME ${ARG_NAME}_tests.shard${_shard} COMMAND ${ARG_NAME}_tests --gtest_brief=1
               WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
      set_tests_properties(${ARG_NAME}_tests.shard${_shard} PROPERTIES ENVIRONMENT
        "${_env};GTEST_TOTAL_SHARDS=${NFDRIVE_TEST_SHARDS};GTEST_SHARD_INDEX=${_shard}")
    endforeach()
    return()
  endif()
  include(GoogleTest)
  gtest_discover_tests(${ARG_NAME}_tests WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "${_env}")
endfunction()

function(nf_add_benchmark)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS} benchmark::benchmark nfdrive_flags)
  target_include_directories(${ARG_NAME} PRIVATE "${PROJECT_SOURCE_DIR}/tests")
endfunction()
