// RuleBaseModel: worked cases, the new membership shapes, gradients against central differences, the
// parameter blocks, the conversion from FuzzySystem and the out-of-universe policy.
#include "nf/core/rule_base_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/random_models.h"
#include "core/random_rule_base.h"
#include "core/random_rule_bases.h"
#include "nf/core/check.h"
#include "nf/core/fuzzy_system.h"

namespace nf {
namespace {

std::vector<double> RandomPoint(const RuleBaseModel& model, double outside, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> x;
  for (const RuleBaseInput& in : model.inputs()) {
    const double span = in.hi - in.lo;
    x.push_back(in.lo - outside * span + (1.0 + 2.0 * outside) * span * unit(*rng));
  }
  return x;
}

RuleBaseInput Input(std::string name, double lo, double hi, std::vector<MembershipFunction> sets) {
  return RuleBaseInput{std::move(name), lo, hi, std::move(sets)};
}

// ---- The new shapes.

TEST(MembershipShapesTest, GbellAndTrapezoidValues) {
  // mu = 1 / (1 + |z|^(2 s)): z = 1 gives 1/2 for every slope, z = 2 with s = 2 gives 1 / 17.
  const MembershipFunction bell = MembershipFunction::Gbell(1.0, 0.5, 2.0);
  EXPECT_DOUBLE_EQ(bell.Value(1.0), 1.0);
  EXPECT_DOUBLE_EQ(bell.Value(1.5), 0.5);
  EXPECT_DOUBLE_EQ(bell.Value(0.5), 0.5);
  EXPECT_DOUBLE_EQ(bell.Value(2.0), 1.0 / 17.0);
  const MembershipFunction trap = MembershipFunction::Trapezoid(0.0, 1.0, 2.0, 4.0, 0.8);
  EXPECT_EQ(trap.center, 1.0);
  EXPECT_EQ(trap.width, 1.0);
  EXPECT_EQ(trap.plateau, 1.0);
  EXPECT_EQ(trap.width_right, 2.0);
  EXPECT_DOUBLE_EQ(trap.Value(-0.1), 0.0);
  EXPECT_DOUBLE_EQ(trap.Value(0.5), 0.4);
  EXPECT_DOUBLE_EQ(trap.Value(1.0), 0.8);
  EXPECT_DOUBLE_EQ(trap.Value(1.7), 0.8);
  EXPECT_DOUBLE_EQ(trap.Value(3.0), 0.4);
  EXPECT_DOUBLE_EQ(trap.Value(4.5), 0.0);
  // With no plateau the trapezoid is the triangle.
  const MembershipFunction tri = MembershipFunction::Triangular(-1.0, 0.5, 3.0, 0.7);
  MembershipFunction flat = tri;
  flat.shape = MembershipShape::kTrapezoid;
  flat.plateau = 0.0;
  for (double x : {-2.0, -1.0, -0.3, 0.5, 1.2, 3.0, 3.5}) {
    EXPECT_EQ(flat.Value(x), tri.Value(x)) << x;
    const MembershipDerivatives a = flat.ValueAndDerivatives(x), b = tri.ValueAndDerivatives(x);
    EXPECT_EQ(a.d_center, b.d_center) << x;
    EXPECT_EQ(a.d_width, b.d_width) << x;
    EXPECT_EQ(a.d_width_right, b.d_width_right) << x;
  }
}

TEST(MembershipShapesTest, DerivativesMatchFiniteDifferences) {
  std::vector<MembershipFunction> sets = {MembershipFunction::Gbell(0.3, 0.7, 2.0, 0.9),
                                          MembershipFunction::Gbell(-0.2, 1.3, 0.8),
                                          MembershipFunction::Trapezoid(-1.0, -0.2, 0.4, 1.5, 0.6),
                                          MembershipFunction::Gaussian(0.1, 0.5),
                                          MembershipFunction::Triangular(-1.2, 0.2, 1.1)};
  for (const MembershipFunction& f : sets) {
    for (double x : {-1.1, -0.65, -0.05, 0.05, 0.37, 0.9, 1.3}) {
      const MembershipDerivatives d = f.ValueAndDerivatives(x);
      EXPECT_DOUBLE_EQ(d.value, f.Value(x));
      auto fd = [&](double MembershipFunction::*field) {
        const double h = 1e-6;
        MembershipFunction up = f, down = f;
        up.*field += h;
        down.*field -= h;
        return (up.Value(x) - down.Value(x)) / (2.0 * h);
      };
      const char* name = MembershipShapeToString(f.shape);
      EXPECT_NEAR(d.d_center, fd(&MembershipFunction::center), 1e-7) << name << " x=" << x;
      EXPECT_NEAR(d.d_width, fd(&MembershipFunction::width), 1e-7) << name << " x=" << x;
      EXPECT_NEAR(d.d_height, fd(&MembershipFunction::height), 1e-7) << name << " x=" << x;
      if (f.shape == MembershipShape::kGbell) {
        EXPECT_NEAR(d.d_slope, fd(&MembershipFunction::slope), 1e-7) << name << " x=" << x;
      }
      if (f.shape == MembershipShape::kTrapezoid) {
        EXPECT_NEAR(d.d_plateau, fd(&MembershipFunction::plateau), 1e-7) << name << " x=" << x;
      }
      if (f.shape == MembershipShape::kTrapezoid || f.shape == MembershipShape::kTriangular) {
        EXPECT_NEAR(d.d_width_right, fd(&MembershipFunction::width_right), 1e-7) << name << " x=" << x;
      }
      // LogValue is log(Value) wherever Value > 0.
      if (d.value > 0.0) {
        EXPECT_NEAR(f.LogValue(x), std::log(d.value), 1e-12) << name << " x=" << x;
      }
    }
  }
}

TEST(MembershipShapesTest, ValidityNamesTheField) {
  MembershipFunction bell = MembershipFunction::Gbell(0.0, 1.0, -1.0);
  std::string error;
  EXPECT_FALSE(bell.IsValid(&error));
  EXPECT_NE(error.find("slope = -1"), std::string::npos) << error;
  MembershipFunction trap = MembershipFunction::Trapezoid(0.0, 1.0, 0.5, 2.0);
  EXPECT_FALSE(trap.IsValid(&error));
  EXPECT_NE(error.find("plateau = -0.5"), std::string::npos) << error;
  trap = MembershipFunction::Trapezoid(0.0, 1.0, 2.0, 2.0);
  EXPECT_FALSE(trap.IsValid(&error));
  EXPECT_NE(error.find("width_right = 0"), std::string::npos) << error;
  for (MembershipShape shape : {MembershipShape::kGbell, MembershipShape::kTrapezoid}) {
    MembershipShape back = MembershipShape::kGaussian;
    ASSERT_TRUE(StringToMembershipShape(MembershipShapeToString(shape), &back));
    EXPECT_EQ(back, shape);
  }
  ParameterBlock block = ParameterBlock::kConsequents;
  ASSERT_TRUE(FromString("shapes", &block));
  EXPECT_EQ(block, ParameterBlock::kShapes);
  EXPECT_EQ(ToString(ParameterBlock::kShapes), "shapes");
}

TEST(MembershipShapesTest, UniformPartitionsOfTheNewShapes) {
  const Partition bells = Partition::Uniform("x", 0.0, 3.0, 4, MembershipShape::kGbell);
  EXPECT_EQ(bells.sets[1].width, 0.5);
  EXPECT_EQ(bells.sets[1].slope, 2.0);
  EXPECT_DOUBLE_EQ(bells.sets[1].Value(1.5), 0.5);  // half-way between centres
  const Partition traps = Partition::Uniform("x", 0.0, 3.0, 4, MembershipShape::kTrapezoid);
  for (double x : {0.0, 0.3, 0.8, 1.25, 2.6, 3.0}) {
    double sum = 0.0;
    for (const MembershipFunction& f : traps.sets) sum += f.Value(x);
    EXPECT_NEAR(sum, 1.0, 1e-15) << x;
  }
}

TEST(MembershipShapesTest, FuzzySystemRefusesTheNewShapes) {
  for (MembershipShape shape : {MembershipShape::kGbell, MembershipShape::kTrapezoid}) {
    try {
      FuzzySystem model({Partition::Uniform("x", 0.0, 1.0, 3, shape)}, "y");
      ADD_FAILURE() << "accepted " << MembershipShapeToString(shape);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(MembershipShapeToString(shape)), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("RuleBaseModel"), std::string::npos) << e.what();
    }
    FuzzySystem model({Partition::Uniform("x", 0.0, 1.0, 3)}, "y");
    EXPECT_THROW(model.SetPartition(0, Partition::Uniform("x", 0.0, 1.0, 3, shape)), InputError);
    EXPECT_EQ(model.input(0), Partition::Uniform("x", 0.0, 1.0, 3));
  }
}

TEST(MembershipShapesTest, FuzzySystemHasAnEmptyShapeBlock) {
  FuzzySystem model({Partition::Uniform("x", 0.0, 1.0, 3, MembershipShape::kTriangular)}, "y");
  EXPECT_EQ(model.ParameterBlockSize(ParameterBlock::kShapes), 0);
  EXPECT_EQ(model.GetParameterBlock(ParameterBlock::kShapes).size(), 0);
  model.SetParameterBlock(ParameterBlock::kShapes, Eigen::VectorXd());
  EXPECT_THROW(model.SetParameterBlock(ParameterBlock::kShapes, Eigen::VectorXd(1)), InputError);
  const double x[] = {0.3};
  Eigen::VectorXd g(5), c;
  EXPECT_EQ(model.BlockGradient(x, ParameterBlock::kShapes, &g), model.Evaluate(x));
  EXPECT_EQ(g.size(), 0);
  const ParameterBlock blocks[] = {ParameterBlock::kShapes, ParameterBlock::kCenters};
  Eigen::VectorXd* const gradients[] = {&g, &c};
  model.BlockGradients(x, blocks, gradients);
  EXPECT_EQ(g.size(), 0);
  EXPECT_EQ(c.size(), 3);
}

// ---- Worked cases.

TEST(RuleBaseModelTest, FirstOrderGridByHand) {
  // Two Gaussians on [0, 2] at 0 and 2 (width 1); y_0 = 1 + 2 x, y_1 = 3 - x.
  RuleBaseModel model = RuleBaseModel::Grid(
      {Input(
          "x", 0.0, 2.0, {MembershipFunction::Gaussian(0.0, 1.0), MembershipFunction::Gaussian(2.0, 1.0)})},
      1,
      "y");
  ASSERT_EQ(model.num_rules(), 2);
  ASSERT_EQ(model.ParameterBlockSize(ParameterBlock::kConsequents), 4);
  Eigen::VectorXd theta(4);
  theta << 1.0, 2.0, 3.0, -1.0;
  model.set_consequents(theta);
  const double mid[] = {1.0};
  EXPECT_NEAR(model.Output(mid), 0.5 * 3.0 + 0.5 * 2.0, 1e-15);  // equal strengths
  const double left[] = {0.0};
  const double e2 = std::exp(-2.0);
  EXPECT_NEAR(model.Output(left), (1.0 * 1.0 + e2 * 3.0) / (1.0 + e2), 1e-15);
  // Clamped: beyond the universe the consequents see the clamped input too.
  const double beyond[] = {-5.0};
  EXPECT_EQ(model.Output(beyond), model.Output(left));
  Eigen::VectorXd r;
  const double y_left = model.Regressor(left, &r);
  EXPECT_NEAR(y_left, r.dot(theta), 1e-15);
  EXPECT_NEAR(r[0], 1.0 / (1.0 + e2), 1e-15);
  EXPECT_EQ(r[1], 0.0);  // phi_0 * x with x = 0
  EXPECT_NEAR(r[2], e2 / (1.0 + e2), 1e-15);
}

TEST(RuleBaseModelTest, ScatterWithMinimumByHand) {
  // Rule 0: x is bell(0, 1, 1) and u is trap(0, 1, 2, 3); rule 1: x is gauss(1, 1) and u is tri(1, 2, 3).
  std::vector<RuleBaseInput> inputs = {
      Input(
          "x", -1.0, 2.0, {MembershipFunction::Gbell(0.0, 1.0, 1.0), MembershipFunction::Gaussian(1.0, 1.0)}),
      Input("u",
            0.0,
            3.0,
            {MembershipFunction::Trapezoid(0.0, 1.0, 2.0, 3.0),
             MembershipFunction::Triangular(1.0, 2.0, 3.0)})};
  RuleBaseModel model = RuleBaseModel::Scatter(std::move(inputs), 0, "y", TNorm::kMinimum);
  model.set_consequents(Eigen::Vector2d(10.0, 20.0));
  // x = 1: bell 1/2, gauss 1; u = 2.5: trap 1/2, tri 1/2. d = (1/2, 1/2).
  const double a[] = {1.0, 2.5};
  EXPECT_DOUBLE_EQ(model.Output(a), 15.0);
  // x = 0: bell 1, gauss e^-0.5; u = 1.5: trap 1, tri 1/2. d = (1, 1/2).
  const double b[] = {0.0, 1.5};
  EXPECT_DOUBLE_EQ(model.Output(b), (10.0 + 0.5 * 20.0) / 1.5);
  Eigen::VectorXd d;
  EXPECT_DOUBLE_EQ(model.FiringStrengths(b, &d), 1.5);
  EXPECT_EQ(d[0], 1.0);
  EXPECT_EQ(d[1], 0.5);
  // Only the set attaining each rule's minimum has gradients. Rule 0: bell and trapezoid tie at 1 and
  // the first input is taken (its centre derivative is 0 at its centre). Rule 1: the triangle (1/2 <
  // e^-0.5).
  Eigen::VectorXd g;
  model.BlockGradient(b, ParameterBlock::kCenters, &g);
  ASSERT_EQ(g.size(), 4);  // sets input by input: bell, gauss, trap, tri
  EXPECT_EQ(g[1], 0.0);    // the Gaussian is not the minimum of rule 1
  EXPECT_EQ(g[2], 0.0);    // the trapezoid ties with the bell in rule 0
  // dY/d(tri centre) = (y_1 - Y) / S * d mu_tri / d centre, mu_tri = 1 + (u - c) on the rising side.
  EXPECT_NEAR(g[3], (20.0 - model.Output(b)) / 1.5 * -1.0, 1e-14);
}

TEST(RuleBaseModelTest, JangGridLayout) {
  std::vector<RuleBaseInput> inputs;
  for (int j = 0; j < 4; ++j) {
    inputs.push_back(RuleBaseInput::FromPartition(
        Partition::Uniform("x" + std::to_string(j), 0.0, 1.0, 2, MembershipShape::kGbell)));
  }
  const RuleBaseModel model = RuleBaseModel::Grid(std::move(inputs), 1, "y");
  EXPECT_EQ(model.num_rules(), 16);
  EXPECT_TRUE(model.IsGrid());
  EXPECT_EQ(model.ParameterBlockSize(ParameterBlock::kConsequents), 80);
  EXPECT_EQ(model.ParameterBlockSize(ParameterBlock::kCenters), 8);
  EXPECT_EQ(model.ParameterBlockSize(ParameterBlock::kShapes), 8);  // one slope per bell
  EXPECT_EQ(model.RuleSet(5, 0), 0);                                // 5 = 0101: last input fastest
  EXPECT_EQ(model.RuleSet(5, 1), 1);
  EXPECT_EQ(model.RuleSet(5, 3), 1);
  EXPECT_EQ(model.FirstNonGaussianInput(), 0);
  const std::vector<ShapeParameter> shapes = model.ShapeParameters();
  ASSERT_EQ(shapes.size(), 8u);
  EXPECT_EQ(shapes[3].input, 1);
  EXPECT_EQ(shapes[3].set, 1);
  EXPECT_EQ(shapes[3].kind, ShapeParameter::Kind::kSlope);
  const std::vector<PremiseScale> scales = model.PremiseScales();
  ASSERT_EQ(scales.size(), 8u);
  EXPECT_EQ(scales[5].input, 2);
  EXPECT_EQ(scales[5].spacing, 1.0);
}

TEST(RuleBaseModelTest, ConstructorValidates) {
  auto set = MembershipFunction::Gaussian(0.0, 1.0);
  EXPECT_THROW(RuleBaseModel({}, {}, 0, "y"), InputError);
  EXPECT_THROW(RuleBaseModel({Input("x", 0, 1, {set})}, {{1}}, 0, "y"), InputError);     // set index
  EXPECT_THROW(RuleBaseModel({Input("x", 0, 1, {set})}, {{0, 0}}, 0, "y"), InputError);  // arity
  EXPECT_THROW(RuleBaseModel({Input("x", 0, 1, {set})}, {{0}}, 2, "y"), InputError);     // order
  EXPECT_THROW(RuleBaseModel({Input("x", 0, 1, {set})}, {{0}}, 0, "y", TNorm::kBoundedDifference),
               InputError);
  EXPECT_THROW(RuleBaseModel({Input("x", 1, 1, {set})}, {{0}}, 0, "y"), InputError);  // universe
  EXPECT_THROW(RuleBaseModel({Input("x", 0, 1, {set}), Input("x", 0, 1, {set})}, {{0, 0}}, 0, "y"),
               InputError);
  EXPECT_THROW(RuleBaseModel::Scatter({Input("x", 0, 1, {set}), Input("u", 0, 1, {set, set})}, 0, "y"),
               InputError);
  try {
    RuleBaseModel({Input("x", 0, 1, {MembershipFunction::Gbell(0, 1, 0)})}, {{0}}, 0, "y");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("input 'x' set 0: slope = 0"), std::string::npos) << e.what();
  }
}

// ---- Gradients against central differences, every shape, both orders, grid and scatter.

struct GradientCase {
  MembershipShape shape;
  bool mixed;
  bool scatter;
  int order;
  TNorm t_norm;
  bool dont_care = false;  // rules that do not care about some inputs (test::WithDontCares)
};

class RuleBaseGradientTest : public ::testing::TestWithParam<GradientCase> {};

TEST_P(RuleBaseGradientTest, MatchesCentralDifferences) {
  const GradientCase c = GetParam();
  std::mt19937_64 rng(77 + static_cast<int>(c.shape) * 10 + c.scatter * 3 + c.order);
  int checked = 0;
  for (int trial = 0; trial < 6; ++trial) {
    test::RandomRuleBaseOptions o;
    o.num_inputs = 1 + trial % 3;
    o.shape = c.shape;
    o.mixed = c.mixed;
    o.scatter = c.scatter;
    o.scatter_rules = 3 + trial;
    o.order = c.order;
    o.t_norm = c.t_norm;
    o.random_heights = trial % 2 == 1;
    RuleBaseModel model = test::RandomRuleBase(o, &rng);
    if (c.dont_care) model = test::WithDontCares(model, 0.4, &rng);
    for (int p = 0; p < 8; ++p) {
      const std::vector<double> x = RandomPoint(model, 0.0, &rng);
      const ParameterBlock blocks[] = {ParameterBlock::kConsequents,
                                       ParameterBlock::kCenters,
                                       ParameterBlock::kWidths,
                                       ParameterBlock::kShapes};
      Eigen::VectorXd g[4];
      Eigen::VectorXd* const gp[] = {&g[0], &g[1], &g[2], &g[3]};
      const double y = model.BlockGradients(x, blocks, gp);
      ASSERT_EQ(y, model.Output(x));
      for (int b = 0; b < 4; ++b) {
        Eigen::VectorXd single;
        EXPECT_EQ(model.BlockGradient(x, blocks[b], &single), y);
        EXPECT_EQ(single, g[b]) << ToString(blocks[b]);
        const Eigen::VectorXd values = model.GetParameterBlock(blocks[b]);
        ASSERT_EQ(values.size(), g[b].size());
        for (Eigen::Index k = 0; k < values.size(); ++k) {
          const double h = 1e-6 * std::max(1.0, std::abs(values[k]));
          RuleBaseModel up = model, down = model;
          Eigen::VectorXd v = values;
          v[k] += h;
          up.SetParameterBlock(blocks[b], v);
          v[k] -= 2.0 * h;
          down.SetParameterBlock(blocks[b], v);
          const double yu = up.Output(x), yd = down.Output(x);
          // Skip the differences that straddle a kink (a piecewise-linear set's foot, shoulder or peak,
          // or a change of the minimum): one-sided differences disagree there.
          const double fd = (yu - yd) / (2.0 * h);
          const double fwd = (yu - y) / h, bwd = (y - yd) / h;
          if (std::abs(fwd - bwd) > 1e-4 * (1.0 + std::abs(fd))) continue;
          EXPECT_NEAR(g[b][k], fd, 1e-6 * (1.0 + std::abs(fd)))
              << ToString(blocks[b]) << " " << k << " trial " << trial << " point " << p;
          ++checked;
        }
      }
      Eigen::VectorXd r;
      const double yr = model.Regressor(x, &r);
      EXPECT_NEAR(yr, r.dot(model.consequents()), 1e-12 * (1.0 + std::abs(y)));
    }
  }
  EXPECT_GT(checked, 100);
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, RuleBaseGradientTest,
    ::testing::Values(GradientCase{MembershipShape::kGaussian, false, false, 0, TNorm::kProduct},
                      GradientCase{MembershipShape::kGaussian, false, true, 1, TNorm::kProduct},
                      GradientCase{MembershipShape::kGbell, false, false, 1, TNorm::kProduct},
                      GradientCase{MembershipShape::kGbell, false, true, 0, TNorm::kProduct},
                      GradientCase{MembershipShape::kTriangular, false, false, 1, TNorm::kProduct},
                      GradientCase{MembershipShape::kTriangular, false, true, 0, TNorm::kProduct},
                      GradientCase{MembershipShape::kTrapezoid, false, false, 0, TNorm::kProduct},
                      GradientCase{MembershipShape::kTrapezoid, false, true, 1, TNorm::kProduct},
                      GradientCase{MembershipShape::kGaussian, true, false, 1, TNorm::kProduct},
                      GradientCase{MembershipShape::kGaussian, true, true, 1, TNorm::kProduct},
                      GradientCase{MembershipShape::kGaussian, true, false, 0, TNorm::kMinimum},
                      GradientCase{MembershipShape::kGaussian, true, true, 1, TNorm::kMinimum},
                      GradientCase{MembershipShape::kGaussian, false, true, 1, TNorm::kProduct, true},
                      GradientCase{MembershipShape::kGbell, false, false, 1, TNorm::kProduct, true},
                      GradientCase{MembershipShape::kGaussian, true, true, 0, TNorm::kProduct, true},
                      GradientCase{MembershipShape::kGaussian, true, false, 1, TNorm::kMinimum, true}));

// ---- Blocks, copies, batch.

TEST(RuleBaseModelTest, SetParameterBlockRefusesInvalidValuesAndKeepsTheModel) {
  std::mt19937_64 rng(5);
  test::RandomRuleBaseOptions o;
  o.mixed = true;
  o.scatter = true;
  const RuleBaseModel model = test::RandomRuleBase(o, &rng);
  for (ParameterBlock block : {ParameterBlock::kConsequents,
                               ParameterBlock::kCenters,
                               ParameterBlock::kWidths,
                               ParameterBlock::kShapes}) {
    RuleBaseModel copy = model;
    Eigen::VectorXd v = copy.GetParameterBlock(block);
    if (v.size() == 0) continue;
    EXPECT_THROW(copy.SetParameterBlock(block, Eigen::VectorXd(v.size() + 1)), InputError);
    v[0] = block == ParameterBlock::kCenters || block == ParameterBlock::kConsequents ? NAN : -1.0;
    EXPECT_THROW(copy.SetParameterBlock(block, v), InputError) << ToString(block);
    EXPECT_TRUE(copy == model) << ToString(block);
    // A valid change round-trips.
    Eigen::VectorXd w = model.GetParameterBlock(block) * 1.01;
    copy.SetParameterBlock(block, w);
    EXPECT_EQ(copy.GetParameterBlock(block), w);
    EXPECT_FALSE(copy == model);
  }
}

TEST(RuleBaseModelTest, CloneOutputBatchAndEquality) {
  std::mt19937_64 rng(9);
  for (int trial = 0; trial < 8; ++trial) {
    test::RandomRuleBaseOptions o;
    o.mixed = true;
    o.scatter = trial % 2 == 0;
    o.order = trial % 3 == 0 ? 0 : 1;
    o.t_norm = trial % 4 == 3 ? TNorm::kMinimum : TNorm::kProduct;
    const RuleBaseModel model = test::RandomRuleBase(o, &rng);
    const std::unique_ptr<TunableModel> clone = model.Clone();
    const auto* typed = dynamic_cast<const RuleBaseModel*>(clone.get());
    ASSERT_NE(typed, nullptr);
    EXPECT_TRUE(*typed == model);
    RowMatrixXd x(50, model.num_inputs());
    for (int k = 0; k < 50; ++k) {
      const std::vector<double> p = RandomPoint(model, 0.2, &rng);
      for (int j = 0; j < model.num_inputs(); ++j) x(k, j) = p[j];
    }
    Eigen::VectorXd y(50);
    model.OutputBatch(x, y);
    for (int k = 0; k < 50; ++k) {
      const double yk = model.Output(std::span<const double>(x.row(k).data(), x.cols()));
      EXPECT_EQ(y[k], yk);
      EXPECT_TRUE(std::isfinite(yk));
    }
  }
}

// ---- Conversion from the grid model.

TEST(RuleBaseModelTest, FromFuzzySystemGivesTheSameOutputs) {
  std::mt19937_64 rng(31);
  double worst = 0.0;
  for (int trial = 0; trial < 24; ++trial) {
    test::RandomModelOptions o;
    o.num_inputs = 1 + trial % 4;
    o.shape = trial % 2 == 0 ? MembershipShape::kGaussian : MembershipShape::kTriangular;
    o.t_norm = trial % 3 == 2 ? TNorm::kMinimum : TNorm::kProduct;
    o.uniform = trial % 4 < 2;
    o.random_heights = trial % 3 == 1;
    const FuzzySystem grid = test::RandomModel(o, &rng);
    const RuleBaseModel model = RuleBaseModel::FromFuzzySystem(grid);
    ASSERT_EQ(model.num_rules(), grid.num_rules());
    EXPECT_TRUE(model.IsGrid());
    EXPECT_EQ(model.GetParameterBlock(ParameterBlock::kCenters),
              grid.GetParameterBlock(ParameterBlock::kCenters));
    EXPECT_EQ(model.GetParameterBlock(ParameterBlock::kWidths),
              grid.GetParameterBlock(ParameterBlock::kWidths));
    EXPECT_EQ(model.PremiseScales().size(), grid.PremiseScales().size());
    for (int p = 0; p < 40; ++p) {
      const std::vector<double> x = RandomPoint(model, p % 4 == 0 ? 0.3 : 0.0, &rng);
      Eigen::VectorXd d;
      if (!(grid.FiringStrengths(x, &d) > 1e-200)) continue;  // the empty-firing fallbacks differ
      const double ours = model.Output(x), theirs = grid.Evaluate(x);
      const double scale = grid.conclusions().cwiseAbs().maxCoeff();
      worst = std::max(worst, std::abs(ours - theirs) / scale);
      EXPECT_NEAR(ours, theirs, 1e-12 * scale) << "trial " << trial;
      for (ParameterBlock block : {ParameterBlock::kConsequents, ParameterBlock::kCenters}) {
        Eigen::VectorXd a, b;
        model.BlockGradient(x, block, &a);
        grid.BlockGradient(x, block, &b);
        EXPECT_LE((a - b).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + b.lpNorm<Eigen::Infinity>()))
            << ToString(block) << " trial " << trial;
      }
    }
  }
  RecordProperty("worst_relative_difference", std::to_string(worst));
  EXPECT_THROW(RuleBaseModel::FromFuzzySystem(
                   FuzzySystem({Partition::Uniform("x", 0, 1, 2)}, "y", TNorm::kBoundedDifference)),
               InputError);
}

// ---- The out-of-universe and underflow policy.

TEST(RuleBaseModelTest, UnderflowIsRescaledExactly) {
  // Narrow Gaussians: at x = 0.5 both memberships underflow (exp(-0.5 (0.5/0.01)^2) = exp(-1250)); the
  // log domain gives the exact ratio exp(-1250 + 1250 * (0.45/0.5)^2 ...) computed here from the
  // exponents.
  for (MembershipShape shape : {MembershipShape::kGaussian, MembershipShape::kGbell}) {
    MembershipFunction a = MembershipFunction::Gaussian(0.0, 0.01),
                       b = MembershipFunction::Gaussian(1.0, 0.01);
    if (shape == MembershipShape::kGbell) {
      a = MembershipFunction::Gbell(0.0, 1e-3, 60.0);
      b = MembershipFunction::Gbell(1.0, 1e-3, 60.0);
    }
    RuleBaseModel model = RuleBaseModel::Grid({Input("x", 0.0, 1.0, {a, b})}, 0, "y");
    model.set_consequents(Eigen::Vector2d(1.0, 2.0));
    const double x[] = {0.499};
    Eigen::VectorXd d;
    EXPECT_EQ(model.FiringStrengths(x, &d), 0.0) << MembershipShapeToString(shape);
    const double la = a.LogValue(x[0]), lb = b.LogValue(x[0]);
    const double wa = 1.0, wb = std::exp(lb - la);
    EXPECT_NEAR(model.Output(x), (wa * 1.0 + wb * 2.0) / (wa + wb), 1e-12) << MembershipShapeToString(shape);
    Eigen::VectorXd g;
    model.BlockGradient(x, ParameterBlock::kCenters, &g);
    EXPECT_TRUE(g.allFinite());
  }
}

TEST(RuleBaseModelTest, EmptyFiringTakesTheNearestRule) {
  // Triangles with a gap between them: at x = 0.5 no rule fires; the second set's foot (0.6) is nearer
  // in its ramp widths ((0.6 - 0.5) / 0.2 = 0.5) than the first's (0.5 - 0.3) / 0.3 = 0.67.
  RuleBaseModel model = RuleBaseModel::Grid({Input("x",
                                                   0.0,
                                                   1.0,
                                                   {MembershipFunction::Triangular(-0.3, 0.0, 0.3),
                                                    MembershipFunction::Triangular(0.6, 0.8, 1.0)})},
                                            1,
                                            "y");
  Eigen::VectorXd theta(4);
  theta << 1.0, 1.0, 5.0, -2.0;
  model.set_consequents(theta);
  const double x[] = {0.5};
  EXPECT_DOUBLE_EQ(model.Output(x), 5.0 - 2.0 * 0.5);
  Eigen::VectorXd r, g;
  EXPECT_DOUBLE_EQ(model.Regressor(x, &r), 4.0);
  EXPECT_EQ(r, (Eigen::Vector4d() << 0.0, 0.0, 1.0, 0.5).finished());
  model.BlockGradient(x, ParameterBlock::kWidths, &g);
  EXPECT_EQ(g, Eigen::Vector2d::Zero());
}

}  // namespace
}  // namespace nf
