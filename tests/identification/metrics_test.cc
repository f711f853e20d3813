#include "nf/identification/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace nf {
namespace {

TEST(MetricsTest, SplitRmsErrorsSeparatesTheMaskedSamples) {
  Eigen::VectorXd measured(5), predicted(5);
  measured << 1.0, 2.0, 3.0, 4.0, 5.0;
  predicted << 4.0, 2.0, -1.0, 5.0, 4.0;  // errors -3, 0, 4, -1, 1
  const std::vector<bool> inside = {true, false, true, false, false};
  const SplitErrors e = SplitRmsErrors(measured, predicted, inside);
  EXPECT_EQ(e.inside_samples, 2);
  EXPECT_EQ(e.outside_samples, 3);
  EXPECT_DOUBLE_EQ(e.inside_rms, std::sqrt((9.0 + 16.0) / 2.0));
  EXPECT_DOUBLE_EQ(e.outside_rms, std::sqrt(2.0 / 3.0));
  EXPECT_DOUBLE_EQ(e.inside_over_outside, e.inside_rms / e.outside_rms);
  // Nothing inside: NaN there and in the ratio.
  const SplitErrors none = SplitRmsErrors(measured, predicted, std::vector<bool>(5, false));
  EXPECT_EQ(none.inside_samples, 0);
  EXPECT_TRUE(std::isnan(none.inside_rms));
  EXPECT_TRUE(std::isnan(none.inside_over_outside));
  // Perfect outside: the ratio is NaN, not infinite.
  Eigen::VectorXd exact = measured;
  exact[0] = 0.0;
  const SplitErrors perfect = SplitRmsErrors(measured, exact, {true, false, false, false, false});
  EXPECT_DOUBLE_EQ(perfect.outside_rms, 0.0);
  EXPECT_TRUE(std::isnan(perfect.inside_over_outside));
}

}  // namespace
}  // namespace nf
