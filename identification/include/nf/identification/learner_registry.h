// The registry of learners: one explicit, alphabetically sorted {name, description, factory} table
// (learner_registry.cc). No self-registration.
//
//   nf::YamlReader options(YAML::Load("{alpha: 0.5, max_epochs: 20}"), "--set");
//   std::unique_ptr<nf::Learner> gd = nf::CreateLearner("gd", &options);
//
// Options are read strictly from a YAML map: an unknown key is an InputError naming it and listing
// the valid keys; an invalid value (e.g. alpha = -1) is an InputError carrying the IsValid() message.
// An unknown learner name is an InputError listing the valid names.
#ifndef NF_IDENTIFICATION_LEARNER_REGISTRY_H_
#define NF_IDENTIFICATION_LEARNER_REGISTRY_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "nf/core/yaml_reader.h"
#include "nf/identification/learner.h"

namespace nf {

struct LearnerEntry {
  std::string name;
  std::string description;  // one line
  // Reads the learner's options from `options` (may be null: all defaults), validates them and builds
  // the learner. Throws InputError for unknown keys or invalid values.
  std::function<std::unique_ptr<Learner>(YamlReader* options)> factory;
};

// The table, sorted by name.
const std::vector<LearnerEntry>& AvailableLearners();
// Builds the learner called `name` with options read from `options` (null: defaults). Calls
// options->Finish(). Throws InputError for an unknown name (listing the valid ones) or bad options.
std::unique_ptr<Learner> CreateLearner(const std::string& name, YamlReader* options = nullptr);
// "cluster, gd, ls_conclusions, ..." for messages.
std::string LearnerNamesList();

}  // namespace nf

#endif  // NF_IDENTIFICATION_LEARNER_REGISTRY_H_
