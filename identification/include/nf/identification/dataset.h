// A supervised dataset: rows of named inputs and one named output.
#ifndef NF_IDENTIFICATION_DATASET_H_
#define NF_IDENTIFICATION_DATASET_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "nf/core/fuzzy_system.h"

namespace nf {

struct Dataset {
  std::vector<std::string> input_names;  // may include lagged columns written "name@k"
  std::string output_name;
  RowMatrixXd inputs;  // one row per sample, one column per input
  Eigen::VectorXd outputs;
  std::string source;  // file it came from, for messages and manifests

  int num_samples() const { return static_cast<int>(outputs.size()); }
  int num_inputs() const { return static_cast<int>(input_names.size()); }
};

}  // namespace nf

#endif  // NF_IDENTIFICATION_DATASET_H_
