// FuzzySystem as a TunableModel: its parameter blocks and their gradients.
#include <string>
#include <vector>

#include "nf/core/check.h"
#include "nf/core/fuzzy_system.h"
#include "nf/core/tunable_model.h"

namespace nf {

std::string ToString(ParameterBlock block) {
  switch (block) {
    case ParameterBlock::kConsequents:
      return "consequents";
    case ParameterBlock::kCenters:
      return "centers";
    case ParameterBlock::kWidths:
      return "widths";
  }
  return "unknown";
}

bool FromString(const std::string& name, ParameterBlock* block) {
  for (ParameterBlock b : {ParameterBlock::kConsequents, ParameterBlock::kCenters, ParameterBlock::kWidths}) {
    if (name == ToString(b)) {
      *block = b;
      return true;
    }
  }
  return false;
}

namespace {
int NumSets(const FuzzySystem& model) {
  int n = 0;
  for (const Partition& p : model.inputs()) n += p.size();
  return n;
}
}  // namespace

int FuzzySystem::ParameterBlockSize(ParameterBlock block) const {
  return block == ParameterBlock::kConsequents ? num_rules() : NumSets(*this);
}

Eigen::VectorXd FuzzySystem::GetParameterBlock(ParameterBlock block) const {
  if (block == ParameterBlock::kConsequents) return conclusions();
  Eigen::VectorXd values(NumSets(*this));
  int k = 0;
  for (const Partition& p : inputs_) {
    for (const MembershipFunction& f : p.sets)
      values[k++] = block == ParameterBlock::kCenters ? f.center : f.width;
  }
  return values;
}

void FuzzySystem::SetParameterBlock(ParameterBlock block, const Eigen::Ref<const Eigen::VectorXd>& values) {
  NF_THROW_UNLESS(values.size() == ParameterBlockSize(block),
                  "FuzzySystem::SetParameterBlock(): " << values.size() << " values for block '"
                                                       << ToString(block) << "', expected "
                                                       << ParameterBlockSize(block));
  if (block == ParameterBlock::kConsequents) {
    set_conclusions(values);
    return;
  }
  std::vector<Partition> partitions = inputs_;
  int k = 0;
  for (int j = 0; j < num_inputs(); ++j) {
    for (MembershipFunction& f : partitions[j].sets)
      (block == ParameterBlock::kCenters ? f.center : f.width) = values[k++];
    std::string error;
    NF_THROW_UNLESS(partitions[j].IsValid(&error), "FuzzySystem::SetParameterBlock(): " << error);
  }
  for (int j = 0; j < num_inputs(); ++j) SetPartition(j, std::move(partitions[j]));
}

double FuzzySystem::BlockGradient(std::span<const double> x, ParameterBlock block,
                                  Eigen::VectorXd* gradient) const {
  if (block == ParameterBlock::kConsequents) return NormalizedBasis(x, gradient);
  ModelGradient g;
  const double y = EvaluateWithGradient(x, &g);
  const std::vector<Eigen::VectorXd>& per_input =
      block == ParameterBlock::kCenters ? g.d_centers : g.d_widths;
  gradient->resize(NumSets(*this));
  int k = 0;
  for (const Eigen::VectorXd& gj : per_input) {
    gradient->segment(k, gj.size()) = gj;
    k += static_cast<int>(gj.size());
  }
  return y;
}

}  // namespace nf
