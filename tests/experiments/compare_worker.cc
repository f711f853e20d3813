// The MPI test's program: `mpirun -n K compare_worker CONFIG OUT` runs RunComparison with the test
// kinds (the nfdrive binary does not have them) and prints the number of ranks.
#include <iostream>

#include "experiments/test_kinds.h"
#include "nf/experiments/compare.h"

#ifdef NFDRIVE_HAVE_MPI
#include <mpi.h>
#endif

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: compare_worker CONFIG OUT\n";
    return 2;
  }
  nf::CompareOptions options;
  options.out_dir = argv[2];
  options.jobs = 1;
  options.quiet = true;
  options.render_plots = false;
  options.extra_kinds = nf::testing::TestKinds();
  try {
    const nf::CompareResult result = nf::RunComparison(argv[1], options);
    if (result.wrote_summary) std::cout << "compare_worker: summary written, ranks " << result.ranks << "\n";
    return result.failed == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "compare_worker: " << e.what() << "\n";
    return 1;
  }
}
