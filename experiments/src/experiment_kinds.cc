#include "nf/experiments/experiment_kind.h"

#include <algorithm>
#include <sstream>

#include "nf/core/check.h"
#include "nf/experiments/kinds.h"

namespace nf {

std::string RunContext::Output(const std::string& name) {
  if (std::find(files.begin(), files.end(), name) == files.end()) files.push_back(name);
  std::filesystem::path path = out_dir / name;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  return path.string();
}

const std::vector<ExperimentKind>& ExperimentKinds() {
  // Sorted by name; one line per kind (its function is in experiments/src/kinds/<area>_kinds.cc).
  static const std::vector<ExperimentKind> kinds = {
  };
  return kinds;
}

const ExperimentKind& FindExperimentKind(const std::string& name, const std::string& where) {
  const auto& kinds = ExperimentKinds();
  for (const auto& kind : kinds) {
    if (kind.name == name) return kind;
  }
  std::ostringstream valid;
  for (const auto& kind : kinds) valid << (valid.tellp() > 0 ? ", " : "") << kind.name;
  std::ostringstream message;
  message << where << ": unknown experiment kind '" << name << "'; valid kinds: " << valid.str();
  throw InputError(message.str());
}

}  // namespace nf
