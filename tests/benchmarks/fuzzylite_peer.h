// fuzzylite as the peer of the benchmark programs: its engine on the same model, imported from
// nfdrive's FLL export with fuzzylite's default settings, and one inference with it.
#ifndef NF_TESTS_BENCHMARKS_FUZZYLITE_PEER_H_
#define NF_TESTS_BENCHMARKS_FUZZYLITE_PEER_H_

#include <fl/Headers.h>

#include <cstdio>
#include <memory>
#include <string>

#include "nf/core/fuzzy_system.h"
#include "nf/core/io/fll_format.h"

namespace nf::bench {

// fuzzylite's engine for an FLL text; says so on stderr if fuzzylite finds it not ready.
inline std::unique_ptr<fl::Engine> FuzzyliteEngine(const std::string& fll) {
  std::unique_ptr<fl::Engine> engine(fl::FllImporter().fromString(fll));
  std::string status;
  if (!engine->isReady(&status)) std::fprintf(stderr, "fuzzylite engine not ready: %s\n", status.c_str());
  return engine;
}

inline std::unique_ptr<fl::Engine> FuzzyliteEngine(const nf::FuzzySystem& model) {
  return FuzzyliteEngine(nf::ModelToFll(model));
}

// The engine's output at x, which holds one value per input variable, in the engine's order.
inline double FuzzyliteEvaluate(fl::Engine* engine, const double* x) {
  const int inputs = static_cast<int>(engine->numberOfInputVariables());
  for (int j = 0; j < inputs; ++j) engine->getInputVariable(j)->setValue(x[j]);
  engine->process();
  return engine->getOutputVariable(0)->getValue();
}

}  // namespace nf::bench

#endif  // NF_TESTS_BENCHMARKS_FUZZYLITE_PEER_H_
