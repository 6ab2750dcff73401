// `uap eval-prediction` and `uap train` through the binary: the shipped SAU model beats CV on a
// fixed set of generated scenarios; missing / corrupt model files give exit 2 and name the file.
#include "cli_run.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

using uap::tools::testing::CliRun;
using uap::tools::testing::read_file;
using uap::tools::testing::run;

const fs::path kModels = fs::path(UAP_REPO_ROOT) / "packages" / "uap_prediction" / "models";

class PredictionCli : public uap::tools::testing::GeneratedDataset<PredictionCli> {
 public:
  static constexpr const char* kStem = "uap_pred_cli";
  // A fixed set: the same seed always gives the same 8 scenarios (2 of each kind).
  static constexpr const char* kGenerateArgs = "--count 8 --seed 4242";
};

TEST_F(PredictionCli, ShippedSauModelBeatsConstantVelocity) {
  ASSERT_TRUE(fs::exists(kModels / "sau" / "model.yaml")) << "the shipped SAU model is missing: " << (kModels / "sau").string();
  const CliRun r = run("eval-prediction --quiet --json --model " + (kModels / "sau").string() + " --scenarios " +
                           gen().string() + " --stride 10",
                       false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 2U);
  const auto& cv = j["rows"][0];
  const auto& sau = j["rows"][1];
  EXPECT_EQ(cv["name"], "CV");
  EXPECT_EQ(sau["name"], "sau");
  ASSERT_GT(cv["samples"].get<int>(), 50);
  EXPECT_EQ(cv["samples"], sau["samples"]);  // the same samples for both
  EXPECT_LT(sau["ade"].get<double>(), cv["ade"].get<double>());
  EXPECT_LT(sau["fde"].get<double>(), cv["fde"].get<double>());
  EXPECT_LT(sau["nll"].get<double>(), cv["nll"].get<double>());
}

TEST_F(PredictionCli, MissingModelIsABadInputNamingTheFile) {
  const fs::path nowhere = *dir_ / "no_model";
  const CliRun r = run("eval-prediction --quiet --model " + nowhere.string() + " --scenarios " + gen().string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find((nowhere / "model.yaml").string()), std::string::npos) << r.out;
}

TEST_F(PredictionCli, CorruptWeightsAreABadInputNamingTheFile) {
  ASSERT_TRUE(fs::exists(kModels / "sau" / "model.yaml"));
  const fs::path copy = *dir_ / "sau_corrupt";
  fs::copy(kModels / "sau", copy, fs::copy_options::recursive);
  {
    std::ofstream out(copy / "member_00" / "weights.pt", std::ios::binary | std::ios::trunc);
    out << "PK not really a zip";
  }
  const CliRun r = run("eval-prediction --quiet --model " + copy.string() + " --scenarios " + gen().string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find((copy / "member_00" / "weights.pt").string()), std::string::npos) << r.out;
}

TEST_F(PredictionCli, TrainRejectsABadConfigNamingTheKey) {
  const fs::path cfg = *dir_ / "bad.yaml";
  {
    std::ofstream out(cfg);
    out << "name: x\nnetwork:\n  head: sau\n  modes: 3\n";
  }
  const CliRun r = run("train --quiet --config " + cfg.string() + " --data " + gen().string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("bad.yaml"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("modes"), std::string::npos) << r.out;
  const CliRun h = run("train --help");
  EXPECT_EQ(h.status, 0);
  EXPECT_NE(h.out.find("--jobs"), std::string::npos);
}

}  // namespace

TEST_F(PredictionCli, CalibrateFitsTheSigmaScaleAndRecordsItInModelYaml) {
  // A copy of the shipped SAU model, reset to scale 1: the fit on the fixed scenarios must bring
  // the 1 sigma fraction near the Gaussian's, and eval-prediction must then measure that.
  const fs::path copy = *dir_ / "sau_calib";
  fs::copy(kModels / "sau", copy, fs::copy_options::recursive);
  {
    const std::string text = read_file(copy / "model.yaml");
    std::ofstream out(copy / "model.yaml", std::ios::trunc);
    out << text.substr(0, text.find("calibration:"));
  }
  const std::string scen = " --scenarios " + gen().string();
  const CliRun dry = run("calibrate --quiet --dry-run --model " + copy.string() + scen);
  ASSERT_EQ(dry.status, 0) << dry.out;
  EXPECT_NE(dry.out.find("dry run"), std::string::npos) << dry.out;
  EXPECT_EQ(read_file(copy / "model.yaml").find("calibration:"), std::string::npos) << "--dry-run wrote model.yaml";
  const CliRun fit = run("calibrate --quiet --model " + copy.string() + scen);
  ASSERT_EQ(fit.status, 0) << fit.out;
  const auto before = nlohmann::json::parse(run("eval-prediction --quiet --json --no-cv --model " + (kModels / "sau").string() + scen, false).out);
  const auto after = nlohmann::json::parse(run("eval-prediction --quiet --json --no-cv --model " + copy.string() + scen, false).out);
  const double in1 = after["rows"][0]["inside_1sigma"].get<double>();
  EXPECT_NEAR(in1, 1.0 - std::exp(-0.5), 0.06) << fit.out;
  EXPECT_DOUBLE_EQ(after["rows"][0]["ade"].get<double>(), before["rows"][0]["ade"].get<double>());  // means unchanged
  // A deterministic head has no sigma: a bad input, and its model.yaml is left alone.
  const CliRun det = run("calibrate --quiet --model " + (kModels / "deterministic").string() + scen);
  EXPECT_EQ(det.status, 2);
  EXPECT_NE(det.out.find("deterministic"), std::string::npos) << det.out;
}
