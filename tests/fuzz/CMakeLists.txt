# libFuzzer targets for every reader of user files (NFDRIVE_FUZZ=ON, clang; see cmake/build.sh test).
# Each target is a CTest test that fuzzes for NFDRIVE_FUZZ_SECONDS from the seed corpus
# corpus/<target>/ (shipped-format examples), under AddressSanitizer and UndefinedBehaviorSanitizer;
# inputs that once crashed a reader are kept in regressions/<target>/ and replayed as their own test.
set(NFDRIVE_FUZZ_SECONDS 10 CACHE STRING "Seconds each fuzz target runs in the suite")
foreach(target model_json fll fis csv yaml)
  add_executable(${target}_fuzzer ${target}_fuzzer.cc)
  target_link_libraries(${target}_fuzzer PRIVATE nfdrive::core nfdrive_flags)
  target_include_directories(${target}_fuzzer PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
  set(_work "${CMAKE_CURRENT_BINARY_DIR}/corpus_${target}")
  file(MAKE_DIRECTORY "${_work}")
  # The first folder receives new inputs; the seed corpus in the source tree is only read.
  add_test(NAME fuzz_${target}
           COMMAND ${target}_fuzzer -max_total_time=${NFDRIVE_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
                   -max_len=4096 -print_final_stats=1 "${_work}" "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}")
  set_tests_properties(fuzz_${target} PROPERTIES ENVIRONMENT "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
  file(GLOB _regressions "${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target}/*")
  if(_regressions)
    add_test(NAME fuzz_${target}_regressions COMMAND ${target}_fuzzer ${_regressions})
  endif()
endforeach()
