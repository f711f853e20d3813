#include "nf/core/fuzzy_system.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "core/random_models.h"
#include "nf/core/check.h"

namespace nf {
namespace {

using test::RandomModel;
using test::RandomModelOptions;

constexpr double kAgreementTolerance = 1e-12;  // relative, fast path vs EvaluateNaive

TEST(MembershipFunctionTest, GaussianIsEquationOne) {
  const MembershipFunction f = MembershipFunction::Gaussian(2.0, 0.5, 0.8);
  EXPECT_DOUBLE_EQ(f.Value(2.0), 0.8);
  EXPECT_DOUBLE_EQ(f.Value(2.5), 0.8 * std::exp(-0.5));
  EXPECT_DOUBLE_EQ(f.Value(1.0), 0.8 * std::exp(-2.0));
}

TEST(MembershipFunctionTest, TriangleValues) {
  const MembershipFunction f = MembershipFunction::Triangular(-1.0, 1.0, 2.0, 0.5);
  EXPECT_DOUBLE_EQ(f.width, 2.0);
  EXPECT_DOUBLE_EQ(f.width_right, 1.0);
  EXPECT_DOUBLE_EQ(f.Value(-1.5), 0.0);
  EXPECT_DOUBLE_EQ(f.Value(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(f.Value(0.0), 0.25);
  EXPECT_DOUBLE_EQ(f.Value(1.0), 0.5);
  EXPECT_DOUBLE_EQ(f.Value(1.5), 0.25);
  EXPECT_DOUBLE_EQ(f.Value(2.0), 0.0);
  EXPECT_DOUBLE_EQ(f.Value(3.0), 0.0);
}

// Central differences of Value with respect to each parameter, at points away from triangle kinks.
TEST(MembershipFunctionTest, DerivativesMatchFiniteDifferences) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double h = 1e-6;
  for (int trial = 0; trial < 400; ++trial) {
    MembershipFunction f;
    f.shape = trial % 2 == 0 ? MembershipShape::kGaussian : MembershipShape::kTriangular;
    f.center = 4.0 * unit(rng) - 2.0;
    f.width = 0.2 + unit(rng);
    f.width_right = 0.2 + unit(rng);
    f.height = 0.3 + 0.6 * unit(rng);
    const double x = 6.0 * unit(rng) - 3.0;
    if (f.shape == MembershipShape::kTriangular) {
      const double kinks[] = {f.center - f.width, f.center, f.center + f.width_right};
      bool near_kink = false;
      for (double k : kinks) near_kink |= std::abs(x - k) < 1e-3;
      if (near_kink) continue;
    }
    const MembershipDerivatives d = f.ValueAndDerivatives(x);
    EXPECT_DOUBLE_EQ(d.value, f.Value(x));
    auto fd = [&](double MembershipFunction::*field) {
      MembershipFunction p = f, m = f;
      p.*field += h;
      m.*field -= h;
      return (p.Value(x) - m.Value(x)) / (2 * h);
    };
    EXPECT_NEAR(d.d_height, fd(&MembershipFunction::height), 1e-7) << trial;
    EXPECT_NEAR(d.d_center, fd(&MembershipFunction::center), 1e-6) << trial;
    EXPECT_NEAR(d.d_width, fd(&MembershipFunction::width), 1e-6) << trial;
    EXPECT_NEAR(d.d_width_right, fd(&MembershipFunction::width_right), 1e-6) << trial;
  }
}

TEST(MembershipFunctionTest, TriangleKinksUseTheRightLimit) {
  const MembershipFunction f = MembershipFunction::Triangular(0.0, 1.0, 3.0);
  // At the peak the falling piece applies: d/d center = 1 / width_right.
  EXPECT_DOUBLE_EQ(f.ValueAndDerivatives(1.0).d_center, 0.5);
  // At the left foot the rising piece applies.
  EXPECT_DOUBLE_EQ(f.ValueAndDerivatives(0.0).d_center, -1.0);
  // At the right foot the function is 0 to the right.
  EXPECT_DOUBLE_EQ(f.ValueAndDerivatives(3.0).d_center, 0.0);
}

TEST(MembershipFunctionTest, ValidityAndShapeNames) {
  std::string error;
  EXPECT_TRUE(MembershipFunction::Gaussian(0, 1).IsValid(&error));
  EXPECT_FALSE(MembershipFunction::Gaussian(0, 0).IsValid(&error));
  EXPECT_NE(error.find("width"), std::string::npos);
  EXPECT_FALSE(MembershipFunction::Gaussian(0, 1, 1.5).IsValid(&error));
  EXPECT_NE(error.find("height"), std::string::npos);
  EXPECT_FALSE(MembershipFunction::Gaussian(std::nan(""), 1).IsValid(&error));
  EXPECT_FALSE(MembershipFunction::Triangular(0, 1, 1).IsValid(&error));
  EXPECT_NE(error.find("width_right"), std::string::npos);
  MembershipShape shape = MembershipShape::kGaussian;
  EXPECT_TRUE(StringToMembershipShape("triangular", &shape));
  EXPECT_EQ(shape, MembershipShape::kTriangular);
  EXPECT_STREQ(MembershipShapeToString(shape), "triangular");
  EXPECT_FALSE(StringToMembershipShape("bell", &shape));
  EXPECT_EQ(shape, MembershipShape::kTriangular);
}

TEST(TNormTest, NamesRoundTripAndValues) {
  for (TNorm t : {TNorm::kProduct, TNorm::kMinimum, TNorm::kBoundedDifference}) {
    TNorm back = TNorm::kProduct;
    ASSERT_TRUE(StringToTNorm(TNormToString(t), &back));
    EXPECT_EQ(back, t);
  }
  TNorm t = TNorm::kMinimum;
  EXPECT_FALSE(StringToTNorm("max", &t));
  EXPECT_EQ(t, TNorm::kMinimum);
  EXPECT_DOUBLE_EQ(ApplyTNorm(TNorm::kProduct, 0.5, 0.4), 0.2);
  EXPECT_DOUBLE_EQ(ApplyTNorm(TNorm::kMinimum, 0.5, 0.4), 0.4);
  EXPECT_DOUBLE_EQ(ApplyTNorm(TNorm::kBoundedDifference, 0.7, 0.6), 0.7 + 0.6 - 1.0);
  EXPECT_DOUBLE_EQ(ApplyTNorm(TNorm::kBoundedDifference, 0.5, 0.4), 0.0);
}

TEST(PartitionTest, UniformGaussianUsesSixtyPercentOfTheSpacing) {
  const Partition p = Partition::Uniform("y", -1.0, 1.0, 5);
  ASSERT_EQ(p.size(), 5);
  EXPECT_EQ(p.sets.front().center, -1.0);
  EXPECT_EQ(p.sets.back().center, 1.0);
  EXPECT_DOUBLE_EQ(p.sets[1].center, -0.5);
  for (const MembershipFunction& s : p.sets) {
    EXPECT_EQ(s.shape, MembershipShape::kGaussian);
    EXPECT_DOUBLE_EQ(s.width, 0.6 * 0.5);
    EXPECT_EQ(s.height, 1.0);
  }
  EXPECT_TRUE(p.IsUniformGrid());
  std::string error;
  EXPECT_TRUE(p.IsValid(&error)) << error;
  const Partition one = Partition::Uniform("v", 0.0, 2.0, 1, MembershipShape::kGaussian, 0.5);
  EXPECT_EQ(one.sets[0].center, 1.0);
  EXPECT_EQ(one.sets[0].width, 1.0);
}

TEST(PartitionTest, UniformTrianglesArePartitionOfUnity) {
  const Partition p = Partition::Uniform("x", 0.0, 3.0, 4, MembershipShape::kTriangular);
  for (double x = 0.0; x <= 3.0; x += 0.01) {
    double sum = 0.0;
    for (const MembershipFunction& s : p.sets) sum += s.Value(x);
    EXPECT_NEAR(sum, 1.0, 1e-14) << x;
  }
  EXPECT_TRUE(p.IsUniformGrid());
}

TEST(PartitionTest, RejectsBadArguments) {
  EXPECT_THROW(Partition::Uniform("x", 0.0, 1.0, 0), InputError);
  EXPECT_THROW(Partition::Uniform("x", 1.0, 1.0, 3), InputError);
  EXPECT_THROW(Partition::Uniform("x", 0.0, std::numeric_limits<double>::infinity(), 3), InputError);
  EXPECT_THROW(Partition::Uniform("x", 0.0, 1.0, 3, MembershipShape::kGaussian, 0.0), InputError);
}

TEST(PartitionTest, IsValidNamesTheProblem) {
  Partition p = Partition::Uniform("x", 0.0, 1.0, 3);
  std::string error;
  p.sets[2].center = 0.2;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_NE(error.find("set 2"), std::string::npos) << error;
  EXPECT_NE(error.find("sorted"), std::string::npos) << error;
  p = Partition::Uniform("x", 0.0, 1.0, 3);
  p.sets[1].width = -0.1;
  EXPECT_FALSE(p.IsValid(&error));
  EXPECT_NE(error.find("width = -0.1"), std::string::npos) << error;
  p = Partition::Uniform("2x", 0.0, 1.0, 3);
  EXPECT_FALSE(p.IsValid(&error));
  p = Partition::Uniform("x", 0.0, 1.0, 3);
  p.sets.clear();
  EXPECT_FALSE(p.IsValid(&error));
}

TEST(PartitionTest, IsUniformGridDetectsIrregularity) {
  Partition p = Partition::Uniform("x", 0.0, 1.0, 5);
  p.sets[2].center += 1e-6;
  EXPECT_FALSE(p.IsUniformGrid());
  p = Partition::Uniform("x", 0.0, 1.0, 5);
  p.sets[3].width *= 1.01;
  EXPECT_FALSE(p.IsUniformGrid());
}

TEST(FuzzySystemTest, ConstructorValidates) {
  std::vector<Partition> inputs = {Partition::Uniform("a", 0, 1, 3), Partition::Uniform("a", 0, 1, 2)};
  EXPECT_THROW(FuzzySystem(inputs, "y"), InputError);
  EXPECT_THROW(FuzzySystem({}, "y"), InputError);
  inputs[1].name = "b";
  inputs[1].sets[1].width = 0.0;
  EXPECT_THROW(FuzzySystem(inputs, "y"), InputError);
  inputs[1] = Partition::Uniform("b", 0, 1, 2);
  const FuzzySystem model(inputs, "y");
  EXPECT_EQ(model.num_rules(), 6);
  EXPECT_EQ(model.num_inputs(), 2);
  EXPECT_EQ(model.input_names(), (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(model.conclusions().isZero());
  std::vector<Partition> huge;
  for (int j = 0; j < 27; ++j) huge.push_back(Partition::Uniform("x" + std::to_string(j), 0, 1, 2));
  EXPECT_THROW(FuzzySystem(huge, "y"), InputError);
}

TEST(FuzzySystemTest, RuleIndexingIsRowMajorLastInputFastest) {
  const FuzzySystem model(
      {Partition::Uniform("a", 0, 1, 7), Partition::Uniform("b", 0, 1, 11), Partition::Uniform("c", 0, 1, 7)},
      "omega");
  EXPECT_EQ(model.num_rules(), 539);
  const int idx[] = {3, 5, 2};
  EXPECT_EQ(model.RuleIndex(idx), (3 * 11 + 5) * 7 + 2);
  for (int l = 0; l < model.num_rules(); ++l) {
    const int back[] = {model.RuleSetIndex(l, 0), model.RuleSetIndex(l, 1), model.RuleSetIndex(l, 2)};
    EXPECT_EQ(model.RuleIndex(back), l);
  }
}

TEST(FuzzySystemTest, SetConclusionsAndPartitionValidate) {
  FuzzySystem model({Partition::Uniform("a", 0, 1, 3), Partition::Uniform("b", 0, 1, 2)}, "y");
  EXPECT_THROW(model.set_conclusions(Eigen::VectorXd::Zero(5)), InputError);
  Eigen::VectorXd w = Eigen::VectorXd::Ones(6);
  w[3] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(model.set_conclusions(w), InputError);
  w[3] = 2.0;
  model.set_conclusions(w);
  EXPECT_EQ(model.conclusions()[3], 2.0);
  EXPECT_THROW(model.SetPartition(0, Partition::Uniform("a", 0, 1, 4)), InputError);
  EXPECT_THROW(model.SetPartition(0, Partition::Uniform("b", 0, 1, 3)), InputError);
  model.SetPartition(0, Partition::Uniform("a", -1, 1, 3));
  EXPECT_EQ(model.input(0).lo, -1.0);
}

TEST(FuzzySystemTest, EvaluateIsEquationFive) {
  // Two inputs with two Gaussian sets each; computed by hand from eq. (5).
  FuzzySystem model({Partition::Uniform("a", 0, 1, 2, MembershipShape::kGaussian, 1.0),
                     Partition::Uniform("b", 0, 2, 2, MembershipShape::kGaussian, 0.5)},
                    "y");
  model.EditConclusions([&](auto& w) { w << 1.0, 2.0, 3.0, 4.0; });
  const double x[] = {0.25, 0.5};
  const double a0 = std::exp(-0.5 * 0.25 * 0.25), a1 = std::exp(-0.5 * 0.75 * 0.75);
  const double b0 = std::exp(-0.5 * 0.5 * 0.5), b1 = std::exp(-0.5 * 1.5 * 1.5);
  const double expected =
      (a0 * b0 * 1 + a0 * b1 * 2 + a1 * b0 * 3 + a1 * b1 * 4) / (a0 * b0 + a0 * b1 + a1 * b0 + a1 * b1);
  EXPECT_NEAR(model.Evaluate(x), expected, 1e-15);
  EXPECT_NEAR(model.EvaluateNaive(x), expected, 1e-15);
  Eigen::VectorXd d;
  const double sum = model.FiringStrengths(x, &d);
  EXPECT_NEAR(d[1], a0 * b1, 1e-15);
  EXPECT_NEAR(sum, d.sum(), 1e-15);
}

struct AgreementCase {
  TNorm t_norm;
  MembershipShape shape;
  bool uniform;
};

class AgreementTest : public ::testing::TestWithParam<AgreementCase> {};

// The fast paths (separable contraction, recurrence, grid walk) against the rule-by-rule loop, inside and
// outside the universe. Positive conclusions make the comparison strictly relative to |Y|; signed ones
// are compared relative to max |omega| (Y itself may cancel to ~0).
TEST_P(AgreementTest, FastPathsMatchNaive) {
  const AgreementCase c = GetParam();
  std::mt19937_64 rng(42 + static_cast<int>(c.t_norm) * 10 + static_cast<int>(c.shape) * 3 + c.uniform);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    RandomModelOptions o;
    o.t_norm = c.t_norm;
    o.shape = c.shape;
    o.uniform = c.uniform;
    o.num_inputs = 1 + trial % 4;
    o.positive_conclusions = trial % 2 == 0;
    FuzzySystem model = RandomModel(o, &rng);
    const double scale = model.conclusions().cwiseAbs().maxCoeff();
    const int m = model.num_inputs();
    Eigen::VectorXd phi, d;
    RowMatrixXd batch(20, m);
    for (int p = 0; p < 20; ++p) {
      std::vector<double> x(m);
      for (int j = 0; j < m; ++j) {
        const Partition& in = model.input(j);
        // 20% of coordinates outside the universe by up to one width of the universe.
        const double span = in.hi - in.lo;
        x[j] = unit(rng) < 0.2 ? in.lo + span * (3.0 * unit(rng) - 1.0) : in.lo + span * unit(rng);
        batch(p, j) = x[j];
      }
      const double naive = model.EvaluateNaive(x);
      const double tol = kAgreementTolerance * (o.positive_conclusions ? std::abs(naive) : scale);
      EXPECT_NEAR(model.Evaluate(x), naive, tol) << "trial " << trial << " point " << p;
      EXPECT_NEAR(model.NormalizedBasis(x, &phi), naive, tol);
      EXPECT_NEAR(phi.sum(), 1.0, 1e-12);
      ModelGradient g;
      EXPECT_NEAR(model.EvaluateWithGradient(x, &g), naive, tol);
      const double sum = model.FiringStrengths(x, &d);
      if (sum > 0.0) {
        EXPECT_NEAR(d.dot(model.conclusions()) / sum, naive, tol);
        EXPECT_LT((phi - d / sum).cwiseAbs().maxCoeff(), 1e-12);
      }
    }
    Eigen::VectorXd y(20);
    model.EvaluateBatch(batch, y);
    for (int p = 0; p < 20; ++p) {
      std::vector<double> x(batch.row(p).data(), batch.row(p).data() + m);
      EXPECT_EQ(y[p], model.Evaluate(x)) << "batch and single-point paths differ";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllTNormsAndShapes, AgreementTest,
    ::testing::Values(AgreementCase{TNorm::kProduct, MembershipShape::kGaussian, true},
                      AgreementCase{TNorm::kProduct, MembershipShape::kGaussian, false},
                      AgreementCase{TNorm::kProduct, MembershipShape::kTriangular, true},
                      AgreementCase{TNorm::kProduct, MembershipShape::kTriangular, false},
                      AgreementCase{TNorm::kMinimum, MembershipShape::kGaussian, true},
                      AgreementCase{TNorm::kMinimum, MembershipShape::kGaussian, false},
                      AgreementCase{TNorm::kMinimum, MembershipShape::kTriangular, true},
                      AgreementCase{TNorm::kBoundedDifference, MembershipShape::kGaussian, true},
                      AgreementCase{TNorm::kBoundedDifference, MembershipShape::kGaussian, false},
                      AgreementCase{TNorm::kBoundedDifference, MembershipShape::kTriangular, true}));

class GradientTest : public ::testing::TestWithParam<AgreementCase> {};

// dY/d(every parameter) against central differences of Evaluate.
TEST_P(GradientTest, MatchesCentralDifferences) {
  const AgreementCase c = GetParam();
  std::mt19937_64 rng(1234 + static_cast<int>(c.t_norm) * 10 + static_cast<int>(c.shape) * 3 + c.uniform);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double h = 1e-6;
  int checked = 0;
  for (int trial = 0; trial < 12; ++trial) {
    RandomModelOptions o;
    o.t_norm = c.t_norm;
    o.shape = c.shape;
    o.uniform = c.uniform;
    o.num_inputs = 1 + trial % 3;
    o.random_heights = true;
    FuzzySystem model = RandomModel(o, &rng);
    const int m = model.num_inputs();
    std::vector<double> x(m);
    for (int j = 0; j < m; ++j)
      x[j] = model.input(j).lo + (model.input(j).hi - model.input(j).lo) * unit(rng);
    ModelGradient g;
    EvaluationStats stats;
    const double y = model.EvaluateWithGradient(x, &g, &stats);
    if (stats.empty_firing > 0) continue;
    ASSERT_EQ(g.d_conclusions.size(), model.num_rules());
    // Conclusions.
    for (int l = 0; l < model.num_rules(); ++l) {
      FuzzySystem p = model, q = model;
      p.EditConclusions([&](auto& w) { w[l] += h; });
      q.EditConclusions([&](auto& w) { w[l] -= h; });
      EXPECT_NEAR(g.d_conclusions[l], (p.Evaluate(x) - q.Evaluate(x)) / (2 * h), 1e-7) << "rule " << l;
    }
    // Membership parameters; a derivative is skipped only where a kink of min / bounded difference /
    // triangles lies within the difference step (detected as one-sided differences that disagree).
    for (int j = 0; j < m; ++j) {
      for (int i = 0; i < model.input(j).size(); ++i) {
        struct Field {
          double MembershipFunction::*member;
          const std::vector<Eigen::VectorXd>* analytic;
          const char* name;
        };
        const Field fields[] = {{&MembershipFunction::center, &g.d_centers, "center"},
                                {&MembershipFunction::width, &g.d_widths, "width"},
                                {&MembershipFunction::width_right, &g.d_widths_right, "width_right"},
                                {&MembershipFunction::height, &g.d_heights, "height"}};
        for (const Field& f : fields) {
          auto eval = [&](double delta) {
            std::vector<Partition> parts = model.inputs();
            parts[j].sets[i].*f.member += delta;
            FuzzySystem copy(parts, model.output_name(), model.t_norm());
            copy.set_conclusions(model.conclusions());
            return copy.Evaluate(x);
          };
          const double yp = eval(h), ym = eval(-h);
          const double forward = (yp - y) / h, backward = (y - ym) / h;
          if (std::abs(forward - backward) > 1e-4 * (1.0 + std::abs(forward))) continue;  // kink
          const double central = (yp - ym) / (2 * h);
          EXPECT_NEAR((*f.analytic)[j][i], central, 1e-6 * (1.0 + std::abs(central)))
              << f.name << " of input " << j << " set " << i << " trial " << trial;
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 50);
}

INSTANTIATE_TEST_SUITE_P(
    AllTNormsAndShapes, GradientTest,
    ::testing::Values(AgreementCase{TNorm::kProduct, MembershipShape::kGaussian, true},
                      AgreementCase{TNorm::kProduct, MembershipShape::kGaussian, false},
                      AgreementCase{TNorm::kProduct, MembershipShape::kTriangular, false},
                      AgreementCase{TNorm::kMinimum, MembershipShape::kGaussian, false},
                      AgreementCase{TNorm::kMinimum, MembershipShape::kTriangular, true},
                      AgreementCase{TNorm::kBoundedDifference, MembershipShape::kGaussian, true}));

TEST(FuzzySystemPolicyTest, InputsOutsideTheUniverseAreClampedAndCounted) {
  std::mt19937_64 rng(5);
  RandomModelOptions o;
  o.num_inputs = 2;
  FuzzySystem model = RandomModel(o, &rng);
  const Partition& a = model.input(0);
  const Partition& b = model.input(1);
  const double mid_b = 0.5 * (b.lo + b.hi);
  EvaluationStats stats;
  const double x_out[] = {a.hi + 5.0, mid_b};
  const double x_edge[] = {a.hi, mid_b};
  EXPECT_EQ(model.Evaluate(x_out, &stats), model.Evaluate(x_edge));
  EXPECT_EQ(stats.evaluations, 1);
  EXPECT_EQ(stats.clamped_inputs, 1);
  const double x_both[] = {-1e300, 1e300};
  model.Evaluate(x_both, &stats);
  EXPECT_EQ(stats.clamped_inputs, 3);
  EXPECT_EQ(stats.evaluations, 2);
  EXPECT_EQ(stats.empty_firing, 0);
}

// Very narrow Gaussians: inside the universe every plain membership underflows. Product: the rescaling
// keeps the exact answer (the nearest rule's conclusion dominates); min / bounded difference fall back.
TEST(FuzzySystemPolicyTest, UnderflowNeverGivesNanOrInf) {
  for (TNorm t : {TNorm::kProduct, TNorm::kMinimum, TNorm::kBoundedDifference}) {
    FuzzySystem model({Partition::Uniform("a", 0, 10, 3, MembershipShape::kGaussian, 0.001),
                       Partition::Uniform("b", 0, 10, 2, MembershipShape::kGaussian, 0.001)},
                      "y",
                      t);
    model.EditConclusions([&](auto& w) { w << 1, 2, 3, 4, 5, 6; });
    EvaluationStats stats;
    const double x[] = {2.4, 1e9};  // nearest centres: a = 0, b = 10 -> rule 1
    const double y = model.Evaluate(x, &stats);
    EXPECT_TRUE(std::isfinite(y));
    EXPECT_EQ(y, 2.0) << TNormToString(t);
    EXPECT_EQ(stats.clamped_inputs, 1);
    if (t == TNorm::kProduct) {
      EXPECT_EQ(stats.rescaled_inputs, 1);  // only input a: b sits on a centre after clamping
      EXPECT_EQ(stats.empty_firing, 0);
    } else {
      EXPECT_EQ(stats.empty_firing, 1);
    }
    Eigen::VectorXd phi;
    EXPECT_EQ(model.NormalizedBasis(x, &phi), 2.0);
    EXPECT_NEAR(phi.sum(), 1.0, 1e-15);
    ModelGradient g;
    EXPECT_EQ(model.EvaluateWithGradient(x, &g), 2.0);
    EXPECT_TRUE(g.d_conclusions.allFinite());
    for (int j = 0; j < 2; ++j) EXPECT_TRUE(g.d_centers[j].allFinite() && g.d_widths[j].allFinite());
    Eigen::VectorXd d;
    EXPECT_EQ(model.FiringStrengths(x, &d), 0.0);  // plain strengths underflow
    EXPECT_EQ(model.EvaluateNaive(x), 2.0);
  }
}

// Y in the log domain, rule by rule (Gaussian sets, product t-norm): a reference that cannot underflow.
double LogDomainReference(const FuzzySystem& model, std::span<const double> x) {
  const int m = model.num_inputs();
  std::vector<double> log_d(model.num_rules(), 0.0);
  for (int l = 0; l < model.num_rules(); ++l) {
    for (int j = 0; j < m; ++j) {
      const MembershipFunction& f = model.input(j).sets[model.RuleSetIndex(l, j)];
      const double z = (std::clamp(x[j], model.input(j).lo, model.input(j).hi) - f.center) / f.width;
      log_d[l] += std::log(f.height) - 0.5 * z * z;
    }
  }
  const double top = *std::max_element(log_d.begin(), log_d.end());
  long double num = 0.0L, den = 0.0L;
  for (int l = 0; l < model.num_rules(); ++l) {
    const long double w = std::exp(static_cast<long double>(log_d[l] - top));
    num += w * model.conclusions()[l];
    den += w;
  }
  return static_cast<double>(num / den);
}

// Every input's memberships are above the underflow threshold but their product is subnormal (or 0):
// every input is then rescaled, so Y keeps its precision instead of degrading or falling back.
TEST(FuzzySystemPolicyTest, SubnormalProductOfSumsIsRescaled) {
  for (int sets : {1, 5}) {
    std::vector<Partition> inputs;
    for (int j = 0; j < 3; ++j) {
      inputs.push_back(
          Partition::Uniform("x" + std::to_string(j), 0, 1, sets, MembershipShape::kGaussian, 0.02));
    }
    FuzzySystem model(inputs, "y");
    model.EditConclusions([&](auto& w) {
      for (int l = 0; l < model.num_rules(); ++l) w[l] = sets == 1 ? 5.0 : l;
    });
    const double x[] = {sets == 1 ? 1.0 : 0.125, sets == 1 ? 1.0 : 0.125, sets == 1 ? 0.0 : 0.125};
    const double reference = LogDomainReference(model, x);
    EvaluationStats stats;
    const double y = model.Evaluate(x, &stats);
    EXPECT_NEAR(y, reference, 1e-12 * std::max(1.0, std::abs(reference))) << sets << " sets per input";
    EXPECT_EQ(stats.empty_firing, 0);
    EXPECT_GT(stats.rescaled_inputs, 0);
    RowMatrixXd batch(1, 3);
    batch << x[0], x[1], x[2];
    Eigen::VectorXd yb(1);
    model.EvaluateBatch(batch, yb);
    EXPECT_EQ(yb[0], y);
    Eigen::VectorXd phi;
    EXPECT_NEAR(model.NormalizedBasis(x, &phi), reference, 1e-12 * std::max(1.0, std::abs(reference)));
    EXPECT_TRUE(phi.allFinite());
    EXPECT_NEAR(phi.sum(), 1.0, 1e-12);
    ModelGradient g;
    EXPECT_NEAR(model.EvaluateWithGradient(x, &g), reference, 1e-12 * std::max(1.0, std::abs(reference)));
    EXPECT_TRUE(g.d_conclusions.allFinite());
    FuzzySystem learner = model;
    learner.OnlineGradientStep(x, reference + 1.0, 0.5);
    EXPECT_TRUE(learner.conclusions().allFinite());
  }
}

TEST(FuzzySystemPolicyTest, TrianglesWithGapsFallBackToTheNearestSet) {
  Partition a;
  a.name = "a";
  a.lo = 0;
  a.hi = 10;
  a.sets = {MembershipFunction::Triangular(0, 1, 2), MembershipFunction::Triangular(7, 8, 9)};
  FuzzySystem model({a}, "y", TNorm::kProduct);
  model.EditConclusions([&](auto& w) { w << -1, 1; });
  EvaluationStats stats;
  const double left[] = {3.0}, right[] = {6.5}, inside[] = {8.5};
  EXPECT_EQ(model.Evaluate(left, &stats), -1.0);
  EXPECT_EQ(model.Evaluate(right, &stats), 1.0);
  EXPECT_EQ(model.Evaluate(inside, &stats), 1.0);
  EXPECT_EQ(stats.empty_firing, 2);
  EXPECT_EQ(model.EvaluateNaive(left), -1.0);
}

TEST(FuzzySystemPolicyTest, FarOutInputsOnRandomModelsAreFinite) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 60; ++trial) {
    RandomModelOptions o;
    o.t_norm = static_cast<TNorm>(trial % 3);
    o.shape = trial % 2 ? MembershipShape::kGaussian : MembershipShape::kTriangular;
    o.num_inputs = 1 + trial % 4;
    o.width_fraction = trial % 5 == 0 ? 1e-3 : 0.6;
    FuzzySystem model = RandomModel(o, &rng);
    std::vector<double> x(model.num_inputs());
    for (double& v : x) v = (unit(rng) - 0.5) * std::pow(10.0, 300 * unit(rng));
    EvaluationStats stats;
    Eigen::VectorXd phi;
    ModelGradient g;
    EXPECT_TRUE(std::isfinite(model.Evaluate(x, &stats)));
    EXPECT_TRUE(std::isfinite(model.NormalizedBasis(x, &phi, &stats)));
    EXPECT_TRUE(std::isfinite(model.EvaluateWithGradient(x, &g, &stats)));
    EXPECT_TRUE(phi.allFinite());
    EXPECT_EQ(stats.evaluations, 3);
  }
}

// Eq. (35) one sample at a time: the separable rank-1 update equals omega += alpha e phi with the dense
// normalised basis, for every t-norm and shape, inside and outside the universe and with underflow.
TEST(FuzzySystemTest, OnlineGradientStepIsEquationThirtyFive) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 48; ++trial) {
    RandomModelOptions o;
    o.t_norm = static_cast<TNorm>(trial % 3);
    o.shape = trial % 2 == 0 ? MembershipShape::kGaussian : MembershipShape::kTriangular;
    o.uniform = trial % 4 < 2;
    o.num_inputs = 1 + trial % 4;
    o.width_fraction = trial % 6 == 5 ? 1e-3 : 0.6;
    FuzzySystem model = RandomModel(o, &rng);
    FuzzySystem reference = model;
    const double scale = model.conclusions().cwiseAbs().maxCoeff();
    for (int k = 0; k < 10; ++k) {
      std::vector<double> x(model.num_inputs());
      for (int j = 0; j < model.num_inputs(); ++j) {
        const Partition& in = model.input(j);
        x[j] = in.lo + (in.hi - in.lo) * (1.4 * unit(rng) - 0.2);
      }
      const double target = scale * (2.0 * unit(rng) - 1.0);
      Eigen::VectorXd phi;
      const double y_ref = reference.NormalizedBasis(x, &phi);
      reference.EditConclusions([&](auto& w) { w += 0.5 * (target - y_ref) * phi; });
      EvaluationStats stats;
      const double y = model.OnlineGradientStep(x, target, 0.5, &stats);
      EXPECT_NEAR(y, y_ref, 1e-12 * scale) << "trial " << trial;
      EXPECT_EQ(stats.evaluations, 1);
      const double drift = (model.conclusions() - reference.conclusions()).cwiseAbs().maxCoeff();
      EXPECT_LE(drift, 1e-12 * scale) << "trial " << trial << " sample " << k;
    }
  }
  // A non-finite step changes nothing.
  FuzzySystem model({Partition::Uniform("a", 0, 1, 3)}, "y");
  const Eigen::VectorXd before = model.conclusions();
  const double x[] = {0.5};
  model.OnlineGradientStep(x, std::numeric_limits<double>::infinity(), 0.5);
  EXPECT_EQ(model.conclusions(), before);
}

// The batched path counts the policy's events exactly as point-by-point evaluation does.
TEST(FuzzySystemPolicyTest, BatchCountsLikeSinglePoints) {
  std::mt19937_64 rng(123);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 12; ++trial) {
    RandomModelOptions o;
    o.t_norm = static_cast<TNorm>(trial % 3);
    o.num_inputs = 1 + trial % 3;
    o.width_fraction = trial % 2 == 0 ? 1e-3 : 0.6;  // narrow sets underflow between centres
    const FuzzySystem model = RandomModel(o, &rng);
    RowMatrixXd x(37, model.num_inputs());
    EvaluationStats single;
    for (int p = 0; p < x.rows(); ++p) {
      for (int j = 0; j < model.num_inputs(); ++j) {
        const Partition& in = model.input(j);
        x(p, j) = in.lo + (in.hi - in.lo) * (1.6 * unit(rng) - 0.3);
      }
      model.Evaluate(std::span<const double>(x.row(p).data(), model.num_inputs()), &single);
    }
    Eigen::VectorXd y(x.rows());
    EvaluationStats batch;
    model.EvaluateBatch(x, y, &batch);
    EXPECT_EQ(batch.evaluations, single.evaluations);
    EXPECT_EQ(batch.clamped_inputs, single.clamped_inputs);
    EXPECT_EQ(batch.rescaled_inputs, single.rescaled_inputs);
    EXPECT_EQ(batch.empty_firing, single.empty_firing);
    EXPECT_TRUE(y.allFinite());
    if (trial % 2 == 0 && o.t_norm == TNorm::kProduct) {
      EXPECT_GT(batch.rescaled_inputs, 0);
    }
  }
}

TEST(FuzzySystemTest, EqualityIsBitwise) {
  std::mt19937_64 rng(3);
  RandomModelOptions o;
  FuzzySystem a = RandomModel(o, &rng);
  FuzzySystem b = a;
  EXPECT_TRUE(a == b);
  b.EditConclusions([](auto& w) { w[0] = std::nextafter(w[0], 1e300); });
  EXPECT_FALSE(a == b);
  b = a;
  b.set_output_name("other");
  EXPECT_FALSE(a == b);
}

}  // namespace
}  // namespace nf
