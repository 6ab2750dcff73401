// `uap dds-run` end to end through the binary: the three DDS processes give the outcome line and
// the JSON of `uap run` (timings aside), bad input is refused with exit status 2.
#include "cli_run.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

using uap::tools::testing::CliRun;
using uap::tools::testing::run;

const std::string kScenario = std::string(UAP_REPO_ROOT) + "/scenarios/default/ZAM_UAPTJunction-1_1_T-1.xml";
const std::string kMethods = std::string(" --methods ") + UAP_REPO_ROOT + "/scenarios/experiments/methods.yaml";

std::vector<nlohmann::json> json_lines(const std::string& out) {
  std::vector<nlohmann::json> v;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) v.push_back(nlohmann::json::parse(line));
  }
  return v;
}

// The outcome line without its timing ("plan X ms mean" differs run to run).
std::string without_timing(const std::string& line) { return std::regex_replace(line, std::regex(", plan [0-9.e+-]+ ms mean"), ""); }

TEST(DdsCli, SameOutcomeLineAsRun) {
  const CliRun local = run("run " + kScenario + " --method cv" + kMethods, false);
  ASSERT_EQ(local.status, 0) << local.out;
  const CliRun dds = run("dds-run " + kScenario + " --method cv --domain 190" + kMethods, false);
  ASSERT_EQ(dds.status, 0) << dds.out;
  const std::string first = dds.out.substr(0, dds.out.find('\n') + 1);
  EXPECT_EQ(without_timing(first), without_timing(local.out));
  EXPECT_NE(dds.out.find("dds: "), std::string::npos) << dds.out;
  EXPECT_NE(dds.out.find(" 0 with an aged prediction, 0 without a trajectory"), std::string::npos) << dds.out;
}

TEST(DdsCli, SameJsonAsRun) {
  const CliRun local = run("run " + kScenario + " --method cv --json" + kMethods, false);
  ASSERT_EQ(local.status, 0) << local.out;
  const CliRun dds = run("dds-run " + kScenario + " --method cv --json --domain 191" + kMethods, false);
  ASSERT_EQ(dds.status, 0) << dds.out;
  auto a = json_lines(local.out);
  auto b = json_lines(dds.out);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GE(a.size(), 2U);
  for (std::size_t i = 0; i + 1 < a.size(); ++i) {
    a[i].erase("plan_ms");
    b[i].erase("plan_ms");
    EXPECT_EQ(a[i], b[i]) << "step line " << i;
  }
  auto oa = a.back().at("outcome");
  auto ob = b.back().at("outcome");
  for (const char* k : {"plan_ms_mean", "plan_ms_max"}) {
    oa.erase(k);
    ob.erase(k);
  }
  EXPECT_EQ(oa, ob);
  const auto& d = b.back().at("dds");
  EXPECT_EQ(d.at("domain").get<int>(), 191);
  EXPECT_EQ(d.at("cycles").get<int>(), ob.at("steps").get<int>());
}

TEST(DdsCli, BadInputIsExitStatus2) {
  const CliRun m = run("dds-run " + kScenario + " --method nope --domain 192" + kMethods);
  EXPECT_EQ(m.status, 2) << m.out;
  EXPECT_NE(m.out.find("unknown method 'nope'"), std::string::npos) << m.out;
  const CliRun f = run("dds-run /no/such.xml --method cv --domain 192" + kMethods);
  EXPECT_EQ(f.status, 2) << f.out;
  EXPECT_NE(f.out.find("/no/such.xml: no such file"), std::string::npos) << f.out;
  const CliRun d = run("dds-run " + kScenario + " --method cv --domain 999" + kMethods);
  EXPECT_EQ(d.status, 2) << d.out;
  EXPECT_NE(d.out.find("--domain '999' is not a DDS domain id"), std::string::npos) << d.out;
  const CliRun h = run("dds-run --help");
  EXPECT_EQ(h.status, 0);
  EXPECT_NE(h.out.find("--trajectory-deadline"), std::string::npos);
}

}  // namespace
