// The registry of learners: one explicit, alphabetically sorted {name, description, factory} table
// (learner_registry.cc), one row per learner. No self-registration. Each learner's options (names,
// aliases, units, ranges, defaults, docs) come from its Options::Serialize (nf/core/option_archive.h).
//
//   nf::YamlReader options(YAML::Load("{alpha: 0.5, max_epochs: 20}"), "--set");
//   std::unique_ptr<nf::Learner> gd = nf::CreateLearner("gd", &options);
//
// Options are read strictly from a YAML map, by name or by the chapter's alias (gd: K = max_epochs): an
// unknown key is an InputError naming it and listing the valid keys; an invalid value (e.g. alpha = -1)
// is an InputError naming file:line:column, key, value and the expected range. An unknown learner name
// is an InputError listing the valid names.
#ifndef NF_IDENTIFICATION_LEARNER_REGISTRY_H_
#define NF_IDENTIFICATION_LEARNER_REGISTRY_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "nf/core/option_archive.h"
#include "nf/core/yaml_reader.h"
#include "nf/identification/learner.h"

namespace nf {

struct LearnerEntry {
  std::string name;
  std::string description;  // one line
  // Reads the learner's options from `options` (may be null: all defaults), validates them and builds
  // the learner. Throws InputError for unknown keys or invalid values.
  std::function<std::unique_ptr<Learner>(YamlReader* options)> factory;
  // Every option with alias, unit, range, default and doc (`nfdrive learners --describe NAME`).
  std::function<OptionDescriber()> describe_options;
  // The option's name if `key` is an alias of it (K -> max_epochs), else `key`.
  std::function<std::string(const std::string& key)> canonical_option;
};

// The table, sorted by name.
const std::vector<LearnerEntry>& AvailableLearners();
// Builds the learner called `name` with options read from `options` (null: defaults). Calls
// options->Finish(). Throws InputError for an unknown name (listing the valid ones) or bad options.
std::unique_ptr<Learner> CreateLearner(const std::string& name, YamlReader* options = nullptr);
// The entry called `name`, or null.
const LearnerEntry* FindLearner(const std::string& name);
// The name of learner `learner`'s option that `key` stands for (its alias or itself); `key` for an
// unknown learner. Overrides use it so that `--set gd.K=20` replaces a `max_epochs` already given.
std::string CanonicalLearnerOptionName(const std::string& learner, const std::string& key);
// One learner step, the one schema of configs and the command line: {name: gd, options: {K: 50}}.
struct LearnerStep {
  std::string name;
  YAML::Node options;            // a map; null: every default
  std::string file = "options";  // where the options come from, for messages (a config file, "--set")
  std::string path;              // their key path there ("learners[1].options"; "gd" for --set gd.K=50)
};

// Reads one step {name: gd, options: {K: 50}} from the map `item` strictly: the name must be a learner
// (the error lists them) and the options are read and validated here (the learner is built again where
// it runs). Calls item->Finish().
LearnerStep ReadLearnerStep(YamlReader* item);
// Reads the list `key` of `config`, [{name: cluster}, {name: gd, options: {alpha: 0.8}}], strictly:
// each name must be a learner (the error lists them) and its options are read and validated here (the
// learners are built again where they run). An absent key gives an empty list.
std::vector<LearnerStep> ReadLearnerSteps(YamlReader* config, const std::string& key);

// Builds the learner of `step` (InputError for an unknown name or bad options, naming file, key path,
// value and what was expected).
std::unique_ptr<Learner> CreateLearner(const LearnerStep& step);

// "cluster, gd, ls_conclusions, ..." for messages.
std::string LearnerNamesList();

}  // namespace nf

#endif  // NF_IDENTIFICATION_LEARNER_REGISTRY_H_
