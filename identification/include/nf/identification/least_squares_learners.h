// Least-squares learners on the cost
//   J = 0.5 * mean_k rho((Y(x_k) - y_k)^2) + 0.5 * lambda * sum_l (omega_l - omega_l^ref)^2,
// rho = identity, Huber or Cauchy with `loss_scale` (output units). The Tikhonov term keeps rules with
// little or no data near a reference: the conclusions the learner started from (regularize_to =
// "initial", the default: e.g. the cluster result) or 0 ("zero"). The weight is relative to the data:
//   lambda = regularization * mean_l (Phi' Phi / N)_ll = regularization * mean_k |phi(x_k)|^2 / R,
// the data weight of an average rule, computed at the start of the fit. Default regularization = 1e-3:
// a rule whose own data weight (Phi' Phi / N)_ll is well above 0.1% of the average rule's follows the
// data; one the data barely reach (the chapter's regions "where a small number or even no examples
// were acquired") stays near its reference instead of taking wild values. In the chapter's chain
// (cluster, then ls_conclusions) the reference is the eq. (13) weighted mean sum_k d_l y / sum_k d_l, a
// convex combination of the outputs, so poorly covered rules stay inside the output's range (test
// PoorlyCoveredRulesStayInTheOutputRangeAfterCluster). Conclusions beyond the output's range can still
// come from well-covered edge rules: with the normalised basis the prediction is a convex combination of
// conclusions, so reaching the output's extremes near the universe's edges needs edge conclusions
// beyond them; a larger regularization pulls them towards the reference at some cost in fit.
//
// `ls_conclusions`: conclusions only. The problem is linear, so it is solved directly by the
// regularised normal equations over the normalised basis phi (Cholesky); robust losses by iteratively
// reweighted least squares. Deterministic. For the product t-norm Phi' W Phi is assembled from the
// separable basis (phi = m_0 (x) m_1 (x) ... , only the distinct products of each input's memberships:
// 51,744 sums instead of 145,530 for 7 x 11 x 7 sets) by one GEMM per block of samples.
// `ls_widths`: conclusions and every set's width (and centres with tune_centers), by Ceres
// (Levenberg-Marquardt, dense normal Cholesky) with the analytic Jacobians of FuzzySystem::
// EvaluateWithGradient; widths bounded below by min_width_fraction x (uniform spacing of the input's
// universe); centres bounded to the universe (a step that would unorder them is rejected). With a robust
// loss every sample is its own Ceres residual block (Ceres applies the loss per block), which costs a
// model copy per sample and evaluation: slower than the plain fit, which uses blocks of 500 samples.
#ifndef NF_IDENTIFICATION_LEAST_SQUARES_LEARNERS_H_
#define NF_IDENTIFICATION_LEAST_SQUARES_LEARNERS_H_

#include <Eigen/Core>
#include <string>
#include <utility>

#include "nf/identification/learner.h"

namespace nf {

struct RegularizedLossOptions {
  // Relative Tikhonov weight (see above), dimensionless; >= 0 (0: none; rules without data then make
  // the problem singular and the fit fails).
  double regularization = 1e-3;
  // "initial" (the conclusions at the start of Fit) or "zero".
  std::string regularize_to = "initial";
  // "none", "huber" or "cauchy".
  std::string loss = "none";
  // Scale of the robust loss (residual size where it departs from squares), output units; > 0.
  double loss_scale = 1.0;
  bool IsValid(std::string* error) const;
};

class LsConclusionsLearner : public Learner {
 public:
  struct Options : RegularizedLossOptions {
    // IRLS iterations for robust losses (1 is used for loss = none); >= 1.
    int max_iterations = 20;
    bool IsValid(std::string* error) const;
  };
  LsConclusionsLearner() = default;
  explicit LsConclusionsLearner(Options options) : options_(std::move(options)) {}
  std::string name() const override { return "ls_conclusions"; }
  LearnerSpecs specs() const override;

 protected:
  bool OptionsAreValid(std::string* error) const override { return options_.IsValid(error); }
  void FitImpl(const Dataset& data, FuzzySystem* model, const FitContext& context,
               LearnerSummary* summary) override;

 private:
  Options options_;
};

class LsWidthsLearner : public Learner {
 public:
  struct Options : RegularizedLossOptions {
    bool tune_centers = false;          // also tune the centres
    int max_iterations = 50;            // Ceres iterations, >= 1
    double max_seconds = 60.0;          // Ceres time budget, > 0
    double min_width_fraction = 0.05;   // width lower bound, fraction of the uniform spacing, > 0
    double function_tolerance = 1e-10;  // Ceres, > 0
    bool IsValid(std::string* error) const;
  };
  LsWidthsLearner() = default;
  explicit LsWidthsLearner(Options options) : options_(std::move(options)) {}
  std::string name() const override { return "ls_widths"; }
  LearnerSpecs specs() const override;

 protected:
  bool OptionsAreValid(std::string* error) const override { return options_.IsValid(error); }
  void FitImpl(const Dataset& data, FuzzySystem* model, const FitContext& context,
               LearnerSummary* summary) override;

 private:
  Options options_;
};

// mean_k |phi(x_k)|^2 / num_rules: the mean diagonal of Phi' Phi / N, the scale of `regularization`.
double MeanBasisEnergy(const FuzzySystem& model, const Dataset& data);

// Solves the regularised (weighted) normal equations (lambda absolute)
//   (Phi' W Phi / N + lambda I) omega = Phi' W y / N + lambda omega_ref
// for the conclusions of `model` (unchanged), Phi the normalised basis of data.inputs. `weights` empty
// means W = I. Returns false if the system is singular (lambda = 0 and rules without data).
bool SolveConclusionsNormalEquations(const FuzzySystem& model, const Dataset& data,
                                     const Eigen::VectorXd& weights, double lambda,
                                     const Eigen::VectorXd& omega_ref, Eigen::VectorXd* omega);

}  // namespace nf

#endif  // NF_IDENTIFICATION_LEAST_SQUARES_LEARNERS_H_
