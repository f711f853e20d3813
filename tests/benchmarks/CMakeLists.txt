# One program per benchmark family; each compares against a peer (fuzzylite) in the same run and prints
# the ratio. Run them with: build/tests/benchmarks/<name>
file(GLOB _benches CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cc")
foreach(_b ${_benches})
  get_filename_component(_n ${_b} NAME_WE)
  nf_add_benchmark(NAME ${_n} SOURCES ${_b} DEPS nfdrive::experiments Fuzzylite::fuzzylite)
endforeach()

# The table and plot script of scaling_benchmark on the JSON of a few fast cases of it (structure only, no
# timings), with the interpreter of the figure scripts.
if(NFDRIVE_BUILD_TESTS)
  if(DEFINED NFDRIVE_PYTHON_EXECUTABLE)
    set(_nf_plot_python "${NFDRIVE_PYTHON_EXECUTABLE}")
  else()
    set(_nf_plot_python /usr/bin/python3)
  endif()
  add_test(NAME benchmarks.scaling_plot
           COMMAND "${_nf_plot_python}" -m pytest -q -p no:cacheprovider
                   "${CMAKE_CURRENT_SOURCE_DIR}/scaling_plot_test.py")
  set_tests_properties(benchmarks.scaling_plot PROPERTIES ENVIRONMENT
    "SCALING_BENCHMARK=$<TARGET_FILE:scaling_benchmark>;PYTHONDONTWRITEBYTECODE=1")
endif()
