#include "nf/experiments/progress.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "nf/experiments/parallel.h"

namespace nf {
namespace {

using ::testing::HasSubstr;

int Count(const std::string& text, const std::string& part) {
  int n = 0;
  for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

TEST(Progress, PlainLinesOnePerItemWithTimeLeft) {
  std::ostringstream out;
  Progress progress("compare", 3, false, Progress::Style::kLines, &out);
  progress.Done("a / gd / seed 1");
  progress.Done("a / gd / seed 2");
  progress.Done("a / rls / seed 1");
  progress.Finish();
  const std::string text = out.str();
  EXPECT_EQ(Count(text, "\n"), 3);
  EXPECT_EQ(Count(text, "\r"), 0);
  EXPECT_THAT(text, HasSubstr("compare: 1/3 done (a / gd / seed 1), 0:00 elapsed, ~0:00 left\n"));
  EXPECT_THAT(text, HasSubstr("compare: 3/3 done (a / rls / seed 1)"));
}

TEST(Progress, BarIsRedrawnInPlaceAndEndedByFinish) {
  std::ostringstream out;
  Progress progress("reproduce", 3, false, Progress::Style::kBar, &out);
  progress.Done("fig08");
  EXPECT_EQ(out.str().find('\n'), std::string::npos);
  EXPECT_THAT(out.str(), HasSubstr("\rreproduce [##########....................] 1/3"));
  EXPECT_THAT(out.str(), HasSubstr("left"));
  progress.Done("fig09");
  progress.Done("fig10");
  EXPECT_EQ(Count(out.str(), "\r"), 3);
  EXPECT_THAT(out.str(), HasSubstr("[##############################] 3/3"));
  progress.Finish();
  EXPECT_EQ(out.str().back(), '\n');
  EXPECT_EQ(Count(out.str(), "\n"), 1);
}

TEST(Progress, QuietPrintsNothingAndThreadsCountEveryItem) {
  std::ostringstream quiet_out;
  Progress quiet("x", 2, true, Progress::Style::kLines, &quiet_out);
  quiet.Done("a");
  quiet.Finish();
  EXPECT_EQ(quiet_out.str(), "");
  std::ostringstream out;
  Progress progress("x", 40, false, Progress::Style::kLines, &out);
  ParallelFor(40, 4, [&](int i) { progress.Done("item " + std::to_string(i)); });
  EXPECT_EQ(Count(out.str(), "\n"), 40);
  EXPECT_THAT(out.str(), HasSubstr("x: 40/40 done"));
}

TEST(Parallel, EveryIndexRunsOnceForAnyNumberOfJobs) {
  for (int jobs : {1, 2, 3, 8}) {
    std::vector<int> hits(17, 0);
    ParallelFor(17, jobs, [&](int i) { ++hits[i]; });
    for (int h : hits) EXPECT_EQ(h, 1) << "jobs " << jobs;
  }
  EXPECT_GE(ResolveJobs(0), 1);
  EXPECT_EQ(ResolveJobs(3), 3);
}

}  // namespace
}  // namespace nf
