// Every claim of the paper configs cites its source: a non-empty `quote` (the chapter's words) and a
// `line` inside the chapter; every setup check has a quote and line or a `source`. The chapter itself
// lies outside the repository, so its length is written here; the quotes are checked against it by
// hand when claims are written, not by this suite.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "nf/experiments/reproduce.h"
#include "nf/experiments/run.h"

namespace nf {
namespace {

namespace fs = std::filesystem;

// Lines of the chapter (Costa Branco & Dente, the seed text the paper configs quote).
constexpr int kChapterLines = 536;

const fs::path kPaperConfigs = fs::path(NFDRIVE_SOURCE_DIR) / "experiments" / "configs" / "paper";

std::vector<fs::path> AllPaperConfigs() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(kPaperConfigs)) {
    if (e.path().extension() == ".yaml") out.push_back(e.path());  // the base-only `_` files too
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(PaperClaims, EveryClaimQuotesTheChapterWithALineInsideIt) {
  const std::vector<fs::path> configs = AllPaperConfigs();
  ASSERT_GE(configs.size(), 12u);
  int claims = 0;
  for (const fs::path& config : configs) {
    SCOPED_TRACE(config.filename().string());
    const YAML::Node resolved = ResolveConfig(config.string(), {});
    for (const char* key : {"claims", "setup_checks"}) {
      const YAML::Node list = resolved[key];
      if (!list || list.IsNull()) continue;
      ASSERT_TRUE(list.IsSequence()) << key;
      for (std::size_t i = 0; i < list.size(); ++i) {
        SCOPED_TRACE(std::string(key) + "[" + std::to_string(i) + "]");
        const YAML::Node item = list[i];
        const bool quoted = item["quote"].IsDefined();
        if (std::string(key) == "claims") {
          ++claims;
          ASSERT_TRUE(quoted);
        }
        if (!quoted) {
          ASSERT_TRUE(item["source"].IsDefined()) << "a setup check without a quote needs a source";
          EXPECT_FALSE(item["line"].IsDefined());
          continue;
        }
        EXPECT_FALSE(item["quote"].as<std::string>().empty());
        ASSERT_TRUE(item["line"].IsDefined());
        const int line = item["line"].as<int>();
        EXPECT_GE(line, 1);
        EXPECT_LE(line, kChapterLines);
      }
    }
  }
  EXPECT_GE(claims, 40);  // the configs state the chapter's claims, not a few
}

TEST(PaperClaims, TheRunnerAcceptsEveryPaperConfigsClaims) {
  for (const fs::path& config : AllPaperConfigs()) {
    SCOPED_TRACE(config.filename().string());
    const YAML::Node resolved = ResolveConfig(config.string(), {});
    for (const char* key : {"claims", "setup_checks"}) {
      if (!resolved[key]) continue;
      nlohmann::json rows;
      // EvaluateClaims parses as the runner does (quote, line or source, metric, min/max); on no metrics
      // every row is "metric not found", with the quote and line carried into the row.
      ASSERT_NO_THROW(rows = EvaluateClaims(resolved[key], nlohmann::json::object(), config.string(), key));
      for (const auto& row : rows) {
        EXPECT_TRUE(row.contains("quote") || std::string(key) == "setup_checks");
        EXPECT_EQ(row.contains("quote"), row.contains("line"));
        EXPECT_FALSE(row["holds"].get<bool>());
      }
    }
  }
}

}  // namespace
}  // namespace nf
