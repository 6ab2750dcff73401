// The `uap` binary end to end: exit codes, messages, JSON keys, pictures.
#include "cli_run.hpp"
#include "info.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

using Outcome = uap::tools::testing::CliRun;
using uap::tools::testing::run;
Outcome run_stdout(const std::string& args) { return run(args, false); }

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("uap_cli_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string sample(const std::string& name) { return std::string(UAP_REPO_ROOT) + "/scenarios/samples/" + name; }

const char* kHighway = "ZAM_UAPSample-1_1_T-1.xml";

}  // namespace

TEST(Cli, HelpAndUsage) {
  EXPECT_EQ(run("--help").status, 0);
  EXPECT_EQ(run("info --help").status, 0);
  EXPECT_EQ(run("").status, 2) << "no sub-command is a usage error";
  EXPECT_EQ(run("frobnicate").status, 2);
  EXPECT_EQ(run("render " + sample(kHighway)).status, 2) << "--out is required";
}

TEST(Cli, InfoTableNamesEveryShippedSample) {
  const Outcome r = run("info " + sample("*.xml"));
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("ZAM_UAPSample-1_1_T-1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ZAM_UAPSample-3_1_T-1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("3 of 3 files read"), std::string::npos) << r.out;
}

TEST(Cli, InfoJsonHasTheDocumentedKeys) {
  const Outcome r = run_stdout("info --json " + sample(kHighway));
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 1u);
  const auto& o = j[0];
  for (const char* key : {"file", "id", "version", "dt", "lanelets", "dynamic_obstacles", "static_obstacles",
                          "planning_problems", "goal_kinds", "route_found", "route_length_m"}) {
    EXPECT_TRUE(o.contains(key)) << key;
  }
  EXPECT_EQ(o["id"], "ZAM_UAPSample-1_1_T-1");
  EXPECT_EQ(o["version"], "2020a");
  EXPECT_EQ(o["lanelets"], 4);
  EXPECT_EQ(o["dynamic_obstacles"], 3);
  EXPECT_EQ(o["static_obstacles"], 0);
  EXPECT_EQ(o["planning_problems"], 1);
  EXPECT_EQ(o["route_found"], true);
  // Ego starts at x = 8 and the goal rectangle begins at x = 165: the route spans the whole road.
  EXPECT_GT(o["route_length_m"].get<double>(), 150.0);
}

TEST(Cli, BadInputExitsWithStatusTwoAndNamesTheFile) {
  const fs::path d = temp_dir();
  const fs::path bad = d / "truncated.xml";
  {
    std::ofstream f(bad);
    f << "<?xml version=\"1.0\"?>\n<commonRoad commonRoadVersion=\"2020a\" benchmarkID=\"X\" timeStepSize=\"0.1\">\n"
         "  <lanelet id=\"1\">\n    <leftBound>\n";
  }
  const Outcome r = run("info " + bad.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("truncated.xml"), std::string::npos) << r.out;
  const Outcome missing = run("info " + (d / "does_not_exist.xml").string());
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.out.find("does_not_exist.xml"), std::string::npos) << missing.out;
  // A bad file among good ones: the good ones are still reported, the status says something failed.
  const Outcome mixed = run("info " + sample(kHighway) + " " + bad.string());
  EXPECT_EQ(mixed.status, 2);
  EXPECT_NE(mixed.out.find("ZAM_UAPSample-1_1_T-1"), std::string::npos);
  fs::remove_all(d);
}

TEST(Cli, RenderWritesPngAndSvg) {
  const fs::path d = temp_dir();
  const fs::path png = d / "scene.png";
  const fs::path svg = d / "scene.svg";
  ASSERT_EQ(run("render " + sample("ZAM_UAPSample-3_1_T-1.xml") + " --out " + png.string() + " --step 20").status, 0);
  ASSERT_EQ(run("render " + sample(kHighway) + " --out " + svg.string()).status, 0);
  std::ifstream f(png, std::ios::binary);
  std::array<unsigned char, 8> sig{};
  f.read(reinterpret_cast<char*>(sig.data()), sig.size());
  EXPECT_EQ(sig, (std::array<unsigned char, 8>{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'}));
  EXPECT_GT(fs::file_size(png), 2000u);
  std::ifstream s(svg);
  const std::string text((std::istreambuf_iterator<char>(s)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("<svg"), std::string::npos);
  // Different steps draw the obstacles at different places: the pictures differ.
  const fs::path png0 = d / "scene0.png";
  ASSERT_EQ(run("render " + sample("ZAM_UAPSample-3_1_T-1.xml") + " --out " + png0.string()).status, 0);
  std::ifstream a(png, std::ios::binary), b(png0, std::ios::binary);
  const std::string ba((std::istreambuf_iterator<char>(a)), {}), bb((std::istreambuf_iterator<char>(b)), {});
  EXPECT_NE(ba, bb);
  fs::remove_all(d);
}

TEST(Cli, RenderRejectsBadOutputAndLeavesNothingBehind) {
  const fs::path d = temp_dir();
  const Outcome bmp = run("render " + sample(kHighway) + " --out " + (d / "x.bmp").string());
  EXPECT_EQ(bmp.status, 2);
  EXPECT_NE(bmp.out.find(".bmp"), std::string::npos) << bmp.out;
  EXPECT_EQ(run("render " + sample(kHighway) + " --out " + (d / "x.png").string() + " --step -3").status, 2);
  EXPECT_EQ(run("render " + sample(kHighway) + " --out " + (d / "no_such_dir" / "x.png").string()).status, 2);
  EXPECT_TRUE(fs::is_empty(d)) << "a failed render left a file behind";
  fs::remove_all(d);
}

TEST(Cli, InfoJsonOnEverySharedScenario) {
  if (!fs::is_directory(UAP_SHARED_SCENARIOS)) GTEST_SKIP() << "no shared scenarios at " << UAP_SHARED_SCENARIOS;
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(UAP_SHARED_SCENARIOS)) n += e.path().extension() == ".xml";
  const Outcome r = run_stdout("info --json " + std::string(UAP_SHARED_SCENARIOS) + "/*.xml");
  ASSERT_EQ(r.status, 0);
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), n);
  std::size_t routed = 0;
  for (const auto& o : j) routed += o["route_found"].get<bool>();
  std::printf("uap info --json: %zu files, %zu with every planning problem routed\n", n, routed);
  EXPECT_GT(routed, n / 2) << "routing fails on most real scenarios";
}
