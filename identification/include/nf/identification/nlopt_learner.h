// `nlopt`: partition tuning with NLopt. The parameters are the centres and widths of every input's
// sets; for each candidate partition the conclusions are re-solved by regularised linear least squares
// (SolveConclusionsNormalEquations, Tikhonov towards the conclusions at the start), so the objective is
//   J(theta) = min_omega 0.5 mean_k (Y(x_k; theta, omega) - y_k)^2 + 0.5 lambda |omega - omega_0|^2,
// lambda = regularization * MeanBasisEnergy at the starting partition (then fixed, so that J is one
// function of theta; see least_squares_learners.h for the relative scale).
// Centres stay ordered inside the universe by a stick-breaking parametrisation with box bounds:
//   c_1 = lo + (hi - lo) t_1,   c_i = c_{i-1} + (hi - c_{i-1}) t_i,   t_i in [0, 1];
// widths are bounded to [min_width_fraction, max_width_fraction] x uniform spacing. Gaussian sets only.
// Gradient-based algorithms (LD_*) get the exact gradient by the envelope theorem (omega optimal):
//   dJ/dtheta = mean_k (Y_k - y_k) dY_k/dtheta.
// Budget: max_evaluations and max_seconds. NLopt's roundoff-limited and forced-stop outcomes (which
// its C++ API throws) return the best point found, with kNoConvergence / kUserSuccess.
#ifndef NF_IDENTIFICATION_NLOPT_LEARNER_H_
#define NF_IDENTIFICATION_NLOPT_LEARNER_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "nf/identification/learner.h"

namespace nf {

class NloptLearner : public Learner {
 public:
  struct Options {
    // NLopt algorithm name: LN_BOBYQA, LN_SBPLX, LN_NELDERMEAD, LN_COBYLA, GN_CRS2_LM, GN_ISRES,
    // LD_LBFGS, LD_MMA, LD_SLSQP (see ValidAlgorithms()).
    std::string algorithm = "LN_BOBYQA";
    int max_evaluations = 200;         // >= 1
    double max_seconds = 30.0;         // > 0
    double relative_tolerance = 1e-6;  // on the parameters (xtol_rel), >= 0
    double regularization = 1e-3;      // relative weight of the inner least squares, > 0
    double min_width_fraction = 0.1;   // width bounds, fraction of the uniform spacing, > 0
    double max_width_fraction = 3.0;   // >= min_width_fraction
    bool tune_centers = true;
    bool tune_widths = true;
    std::uint64_t seed = 1;  // NLopt's seed (stochastic GN_ algorithms)
    bool IsValid(std::string* error) const;
  };
  static const std::vector<std::string>& ValidAlgorithms();

  NloptLearner() = default;
  explicit NloptLearner(Options options) : options_(std::move(options)) {}
  std::string name() const override { return "nlopt"; }
  LearnerSpecs specs() const override;

  // The objective and its gradient (if `gradient` is non-null) at parameter vector `theta` for the
  // partition structure of `model` (for tests and benchmarks). Sets `model`'s partitions and conclusions
  // to the evaluated point. Returns +inf for an invalid point.
  // `lambda` is the absolute Tikhonov weight.
  double Objective(const std::vector<double>& theta, const Dataset& data, const Eigen::VectorXd& omega_ref,
                   double lambda, FuzzySystem* model, std::vector<double>* gradient) const;
  // theta of the model's current partitions (clamped into the bounds).
  std::vector<double> Encode(const FuzzySystem& model) const;
  void Bounds(const FuzzySystem& model, std::vector<double>* lower, std::vector<double>* upper) const;

 protected:
  bool OptionsAreValid(std::string* error) const override { return options_.IsValid(error); }
  void FitImpl(const Dataset& data, FuzzySystem* model, const FitContext& context,
               LearnerSummary* summary) override;

 private:
  void Decode(const std::vector<double>& theta, FuzzySystem* model) const;
  Options options_;
};

}  // namespace nf

#endif  // NF_IDENTIFICATION_NLOPT_LEARNER_H_
