# One program per benchmark family; each compares against a peer (fuzzylite) in the same run and prints
# the ratio. Run them with: build/tests/benchmarks/<name>
file(GLOB _benches CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cc")
foreach(_b ${_benches})
  get_filename_component(_n ${_b} NAME_WE)
  nf_add_benchmark(NAME ${_n} SOURCES ${_b} DEPS nfdrive::experiments Fuzzylite::fuzzylite)
endforeach()
