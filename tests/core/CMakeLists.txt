nf_add_test_suite(NAME core DEPS nfdrive::core $<$<TARGET_EXISTS:Fuzzylite::fuzzylite>:Fuzzylite::fuzzylite>)
# The oracle tests (fuzzylite_oracle_test.cc) run Debian's `fuzzylite` command and link its library.
if(TARGET core_tests AND TARGET Fuzzylite::fuzzylite)
  target_compile_definitions(core_tests PRIVATE NFDRIVE_HAVE_FUZZYLITE=1)
endif()
if(TARGET core_tests AND Fuzzylite_EXECUTABLE)
  target_compile_definitions(core_tests PRIVATE NFDRIVE_FUZZYLITE_EXECUTABLE="${Fuzzylite_EXECUTABLE}")
endif()
target_include_directories(core_tests PRIVATE "${PROJECT_SOURCE_DIR}/core/src")  # internal kernels (gaussian_membership_test.cc)

# The kernel tests alone, for builds on another vector target (cmake/build.sh builds them for x86-64-v3):
# evaluation, derivatives, truncation and the vector kernels, whose batch and single-point results must
# agree bit for bit there too; without the file-format and oracle tests. Not registered with CTest.
if(TARGET core_tests)
  set(_nf_kernel_tests basis_truncation_test.cc defuzzifier_test.cc fuzzy_system_test.cc
      gaussian_membership_test.cc kronecker_tail_test.cc linear_model_test.cc parallel_test.cc
      rule_base_dont_care_test.cc rule_base_model_test.cc rule_base_vector_kernel_test.cc sparse_firing_test.cc
      tunable_model_test.cc uniform_gaussian_grid_test.cc vector_exp_test.cc)
  add_executable(core_kernel_tests EXCLUDE_FROM_ALL ${_nf_kernel_tests})
  target_link_libraries(core_kernel_tests PRIVATE nfdrive::core GTest::gtest GTest::gtest_main GTest::gmock
                                                  nfdrive_flags)
  target_include_directories(core_kernel_tests PRIVATE "${PROJECT_SOURCE_DIR}/tests"
                                                       "${PROJECT_SOURCE_DIR}/core/src")
endif()
