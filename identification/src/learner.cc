#include "nf/identification/learner.h"

#include <cstdio>
#include <sstream>

#include "nf/core/check.h"

namespace nf {

const char* TerminationTypeToString(TerminationType type) {
  switch (type) {
    case TerminationType::kConvergence: return "CONVERGENCE";
    case TerminationType::kNoConvergence: return "NO_CONVERGENCE";
    case TerminationType::kUserSuccess: return "USER_SUCCESS";
    case TerminationType::kUserFailure: return "USER_FAILURE";
    case TerminationType::kFailure: return "FAILURE";
  }
  return "UNKNOWN";
}

std::string LearnerSummary::BriefReport() const {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), "%s: %s, %d %s, cost %.4g -> %.4g, %.3g s", learner.c_str(),
                TerminationTypeToString(termination_type), iterations, iteration_unit.c_str(), initial_cost,
                final_cost, wall_time_seconds);
  std::string report = buffer;
  if (termination_type == TerminationType::kFailure || termination_type == TerminationType::kUserFailure) {
    report += " (" + message + ")";
  }
  return report;
}

std::string LearnerSummary::FullReport() const {
  std::ostringstream os;
  os.precision(6);
  os << "Learner summary (" << learner << ")\n"
     << "  termination:        " << TerminationTypeToString(termination_type) << "\n"
     << "  message:            " << message << "\n"
     << "  " << iteration_unit << ": " << iterations << "\n"
     << "  parameters tuned:   " << num_parameters_tuned << "\n"
     << "  initial cost:       " << initial_cost << "\n"
     << "  final cost:         " << final_cost << "\n"
     << "  wall time (s):      " << wall_time_seconds << "\n";
  if (!cost_history.empty()) {
    os << "  cost history:      ";
    for (double c : cost_history) os << " " << c;
    os << "\n";
  }
  return os.str();
}

bool Learner::Update(std::span<const double> /*x*/, double /*error*/, FuzzySystem* /*model*/) {
  NF_DEMAND_MSG(false, "Learner::Update(): learner '" << name() << "' has no online step (specs().online is false)");
  return false;
}

}  // namespace nf
