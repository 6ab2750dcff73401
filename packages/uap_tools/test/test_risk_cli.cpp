// `uap risk [--json] FILE|-` through the binary, against uap::risk::evaluate_case in-process.
#include "uap_risk/risk_case.hpp"
#include "uap_risk/risk_models.hpp"

#include "cli_run.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

using uap::tools::testing::CliRun;
using uap::tools::testing::run;

const std::string kExample = std::string(UAP_REPO_ROOT) + "/packages/uap_risk/examples/oncoming_and_pedestrian.json";

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

fs::path temp_file(const std::string& stem, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / (stem + "_" + std::to_string(::getpid()) + ".json");
  std::ofstream(p) << text;
  return p;
}

TEST(RiskCli, JsonHasEveryModelAndMatchesTheLibrary) {
  const CliRun r = run("risk --json " + kExample, false);
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  const nlohmann::json expected = uap::risk::evaluate_case(read_json(kExample));
  for (const char* key : {"ego", "obstacles", "totals", "models", "checks", "parameters"}) {
    EXPECT_TRUE(out.contains(key)) << key;
  }
  const auto& totals = out.at("totals");
  for (const std::string& name : uap::risk::risk_model_names()) {
    ASSERT_TRUE(out.at("models").contains(name)) << name;
    const auto& m = out.at("models").at(name);
    const double total = m.at("total").get<double>();
    EXPECT_TRUE(std::isfinite(total)) << name;
    EXPECT_GE(total, 0.0) << name;
    EXPECT_NEAR(total, expected.at("models").at(name).at("total").get<double>(), 1e-12) << name;
    // The totals block repeats the models' totals.
    const std::string prefix = "comprehensive_";
    const double listed = name.rfind(prefix, 0) == 0 ? totals.at("comprehensive").at(name.substr(prefix.size())).get<double>()
                                                     : totals.at(name).get<double>();
    EXPECT_EQ(listed, total) << name;
    double sum = 0.0;
    for (const auto& o : m.at("per_obstacle")) sum += o.at("risk").get<double>();
    EXPECT_NEAR(sum, total, 1e-12) << name;
  }
  for (const char* v : {"sau", "lau", "ic", "mc", "layered"}) {
    ASSERT_TRUE(out.at("checks").contains(v)) << v;
    EXPECT_EQ(out.at("checks").at(v).at("pass"), expected.at("checks").at(v).at("pass")) << v;
  }
  // Per-step traces: one entry per prediction step for every obstacle, member and mode.
  ASSERT_EQ(out.at("obstacles").size(), read_json(kExample).at("obstacles").size());
  for (const auto& o : out.at("obstacles")) {
    for (const auto& member : o.at("members")) {
      for (const auto& mode : member.at("modes")) {
        EXPECT_EQ(mode.at("p_collision").size(), mode.at("harm").size());
        EXPECT_EQ(mode.at("p_collision").size(), mode.at("risk").size());
      }
    }
  }
}

TEST(RiskCli, StdinEqualsFile) {
  const CliRun a = run("risk --json " + kExample, false);
  const CliRun b = run("risk --json - < " + kExample, false);
  ASSERT_EQ(a.status, 0);
  ASSERT_EQ(b.status, 0) << b.out;
  EXPECT_EQ(a.out, b.out);
}

TEST(RiskCli, TableListsEveryModel) {
  const CliRun r = run("risk " + kExample, false);
  ASSERT_EQ(r.status, 0) << r.out;
  for (const std::string& name : uap::risk::risk_model_names()) {
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
  }
  EXPECT_NE(r.out.find("preliminary checks"), std::string::npos);
}

TEST(RiskCli, MissingFileIsBadInputNamingTheFile) {
  const CliRun r = run("risk --json /nonexistent/case.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("/nonexistent/case.json"), std::string::npos) << r.out;
}

TEST(RiskCli, InvalidJsonIsBadInputNamingTheFile) {
  const fs::path p = temp_file("uap_risk_cli_broken", "{\"ego\": [1, 2,");
  const CliRun r = run("risk --json " + p.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find(p.string()), std::string::npos) << r.out;
  fs::remove(p);
}

TEST(RiskCli, BadCovarianceIsBadInputNamingFileAndElement) {
  nlohmann::json c = read_json(kExample);
  auto& cov = c["obstacles"][0]["prediction"]["members"][0]["modes"][0]["steps"][3]["cov"];
  cov = nlohmann::json::array({nlohmann::json::array({1.0, 2.0}), nlohmann::json::array({2.0, 1.0})});
  const fs::path p = temp_file("uap_risk_cli_cov", c.dump());
  const CliRun r = run("risk --json " + p.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find(p.string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("obstacles[0].prediction.members[0].modes[0].steps[3].cov"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("positive definite"), std::string::npos) << r.out;
  fs::remove(p);
}

TEST(RiskCli, MissingArgumentIsUsageError) {
  EXPECT_EQ(run("risk").status, 2);
}

}  // namespace
