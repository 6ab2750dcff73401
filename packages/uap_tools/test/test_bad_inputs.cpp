// The bad-input catalogue (test/bad_inputs/, listed in its README.md) through the `uap` binary: every
// command that reads a kind of file, given each malformed file of that kind, exits 2 with a message
// that names the file, the element and the problem, and writes nothing at its output paths. The large
// and deeply nested cases, a folder given as a file, and broken model folders are made here, not
// committed.
#include "cli_run.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace {

using uap::tools::testing::CliRun;
using uap::tools::testing::read_file;
using uap::tools::testing::run;

const fs::path kCatalogue = fs::path(UAP_REPO_ROOT) / "packages" / "uap_tools" / "test" / "bad_inputs";
const fs::path kModels = fs::path(UAP_REPO_ROOT) / "packages" / "uap_prediction" / "models";

/// A fresh folder for one test's outputs (and its generated inputs), removed afterwards.
class BadInputs : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    tmp_ = fs::temp_directory_path() / ("uap_bad_inputs_" + std::to_string(::getpid())) / name;
    fs::remove_all(tmp_);
    fs::create_directories(tmp_);
  }
  void TearDown() override { fs::remove_all(tmp_.parent_path()); }

  /// `uap ARGS` must exit 2, say every one of `parts` (file, element, problem), none of `never`,
  /// and leave nothing at `outputs`.
  static void expect_bad(const std::string& args, const std::vector<std::string>& parts,
                         const std::vector<fs::path>& outputs = {}, const std::vector<std::string>& never = {}) {
    SCOPED_TRACE("uap " + args);
    const CliRun r = run(args);
    EXPECT_EQ(r.status, 2) << r.out;
    for (const auto& p : parts) EXPECT_NE(r.out.find(p), std::string::npos) << "'" << p << "' not in:\n" << r.out;
    for (const auto& p : never) EXPECT_EQ(r.out.find(p), std::string::npos) << "'" << p << "' in:\n" << r.out;
    EXPECT_EQ(r.out.find("std::"), std::string::npos) << "a C++ exception name instead of a message:\n" << r.out;
    for (const auto& o : outputs) EXPECT_FALSE(fs::exists(o)) << o << " was written by: uap " << args;
  }

  /// Every command that reads one scenario or a suite of them, on `file`; `drive_only`: only those
  /// that drive it (run, compare, dds-run).
  void expect_bad_scenario(const fs::path& file, std::vector<std::string> parts, const std::vector<std::string>& never = {},
                           bool drive_only = false) const {
    const std::string f = file.string();
    parts.insert(parts.begin(), f);
    if (!drive_only) {
      expect_bad("info " + f, parts, {}, never);
      expect_bad("render " + f + " --out " + (tmp_ / "scene.png").string(), parts, {tmp_ / "scene.png"}, never);
    }
    expect_bad("run " + f + " --method cv --render " + (tmp_ / "run").string() + " --solution " + (tmp_ / "s.xml").string(),
               parts, {tmp_ / "run", tmp_ / "s.xml"}, never);
    expect_bad("compare " + f + " --method cv --out " + (tmp_ / "compare").string(), parts, {tmp_ / "compare"}, never);
    if (!drive_only) {
      expect_bad("evaluate --quiet --scenarios " + f + " --method cv --out " + (tmp_ / "evaluate").string(), parts,
                 {tmp_ / "evaluate"}, never);
    }
    expect_bad("dds-run " + f + " --method cv --domain 151", parts, {}, never);
  }

  void expect_bad_case(const fs::path& file, std::vector<std::string> parts) const {
    parts.insert(parts.begin(), file.string());
    expect_bad("risk " + file.string(), parts);
    expect_bad("risk --json " + file.string(), parts);
  }

  fs::path tmp_;
};

fs::path scenario(const std::string& name) { return kCatalogue / "scenario" / name; }

// ------------------------------------------------------------------ CommonRoad XML

struct ScenarioCase {
  const char* file;
  std::vector<std::string> parts;  ///< the element and the problem
};

const std::vector<ScenarioCase> kScenarioCases = {
    {"bad_truncated.xml", {"line 27", "malformed XML", "truncated?"}},
    {"bad_wrong_root.xml", {"scenario (line 3)", "root element is <scenario>, expected <commonRoad>"}},
    {"bad_unknown_version.xml", {"commonRoad (line 3)", "unknown commonRoadVersion '2019x'"}},
    {"bad_missing_timestep.xml", {"commonRoad (line 3)", "missing attribute timeStepSize"}},
    {"bad_missing_bound.xml", {"lanelet 1 (line 4)", "missing <leftBound>"}},
    {"bad_missing_shape.xml", {"dynamicObstacle 7 (line 8)", "missing <shape>"}},
    {"bad_not_a_number.xml", {"dynamicObstacle 7", "initialState/position/point/x (line 12)", "'forty' is not a number"}},
    {"bad_nan.xml", {"dynamicObstacle 7", "initialState/velocity/exact (line 15)", "'NaN' is not a finite number"}},
    {"bad_inf.xml", {"lanelet 1", "leftBound/point/x (line 5)", "'inf' is not a finite number"}},
    {"bad_minus_inf.xml", {"planningProblem 100", "goalState/position/rectangle/center/x", "'-inf' is not a finite number"}},
    {"bad_negative_size.xml", {"dynamicObstacle 7", "shape/rectangle (line 10)", "length and width must be positive"}},
    {"bad_empty_lanelets.xml", {"commonRoad (line 3)", "no <lanelet>: the road network is empty"}},
    {"bad_self_intersecting.xml", {"dynamicObstacle 7", "shape/polygon", "edges 1 and 3 cross: the polygon intersects itself"}},
    {"bad_duplicate_lanelet.xml", {"lanelet 1 (line 8)", "duplicate lanelet id"}},
    {"bad_duplicate_obstacle.xml", {"dynamicObstacle 7 (line 32)", "duplicate obstacle id"}},
    {"bad_missing_lanelet_ref.xml", {"lanelet 1 (line 4)", "successor (line 7)", "successor ref 99 names no lanelet"}},
    {"bad_goal_interval.xml", {"planningProblem 100", "goalState/time", "intervalStart is greater than intervalEnd"}},
    {"bad_empty.xml", {"the file is empty", "not a CommonRoad file"}},
};

TEST_F(BadInputs, TheControlScenarioIsReadByEveryCommand) {
  // The catalogue's scenarios are this file with one thing broken: it must itself be fine.
  const std::string f = scenario("valid_minimal.xml").string();
  const CliRun info = run("info " + f);
  ASSERT_EQ(info.status, 0) << info.out;
  EXPECT_NE(info.out.find("1 of 1 files read"), std::string::npos) << info.out;
  const CliRun r = run("run " + f + " --method cv");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("success"), std::string::npos) << r.out;
}

TEST_F(BadInputs, EveryMalformedScenarioIsRejectedByEveryCommand) {
  for (const ScenarioCase& c : kScenarioCases) {
    SCOPED_TRACE(c.file);
    ASSERT_TRUE(fs::exists(scenario(c.file))) << scenario(c.file);
    expect_bad_scenario(scenario(c.file), c.parts);
  }
}

TEST_F(BadInputs, PlainTextIsNotXmlRatherThanTruncated) {
  expect_bad_scenario(scenario("bad_plain_text.xml"), {"no XML element in the file", "not a CommonRoad file"}, {"truncated"});
}

TEST_F(BadInputs, AFolderGivenAsAScenarioIsNamedAsAFolder) {
  // Was: "std::bad_alloc" (info, render, run, compare) and exit 1 after 22 s in dds-run.
  const fs::path dir = tmp_ / "suite.xml";
  fs::create_directories(dir);
  const std::string f = dir.string();
  const std::vector<std::string> parts = {f, "is a folder, not a CommonRoad file"};
  expect_bad("info " + f, parts);
  expect_bad("render " + f + " --out " + (tmp_ / "scene.png").string(), parts, {tmp_ / "scene.png"});
  expect_bad_scenario(dir, {"is a folder, not a CommonRoad file"}, {}, true);
  // evaluate takes folders: this one holds no scenario.
  expect_bad("evaluate --quiet --scenarios " + f + " --method cv --out " + (tmp_ / "ev").string(),
             {f, "no scenario (*.xml) in the folder"}, {tmp_ / "ev"});
}

TEST_F(BadInputs, AScenarioWithoutPlanningProblemCannotBeDriven) {
  // info and render describe such a file and evaluate counts it as skipped (docs/cli.md); the
  // commands that drive it say why they cannot.
  const fs::path f = scenario("bad_no_planning_problem.xml");
  EXPECT_EQ(run("info " + f.string()).status, 0);
  expect_bad_scenario(f, {"no planning problem"}, {}, true);
}

TEST_F(BadInputs, AHugeScenarioIsRefusedBeforeItIsRead) {
  // 1 GiB declared (a sparse file: no disk, and the reader must not allocate it either).
  const fs::path f = tmp_ / "huge.xml";
  std::ofstream(f) << "<?xml version=\"1.0\"?>\n<commonRoad commonRoadVersion=\"2020a\" timeStepSize=\"0.1\">\n";
  fs::resize_file(f, std::uintmax_t{1} << 30);
  expect_bad_scenario(f, {"the file has 1024 MiB, more than the 256 MiB"});
}

TEST_F(BadInputs, DeepNestingIsAnErrorNotACrash) {
  const fs::path f = tmp_ / "deep.xml";
  {
    std::ofstream out(f);
    out << "<?xml version=\"1.0\"?>\n<commonRoad commonRoadVersion=\"2020a\" timeStepSize=\"0.1\">\n<lanelet id=\"1\">"
           "<leftBound><point><x>";
    for (int i = 0; i < 100000; ++i) out << "<a>";
    for (int i = 0; i < 100000; ++i) out << "</a>";
    out << "</x><y>0</y></point></leftBound></lanelet>\n</commonRoad>\n";
  }
  expect_bad_scenario(f, {"lanelet 1 (line 3)", "leftBound/point/x", "empty number"});
}

TEST_F(BadInputs, RenderRejectsAStepOutsideTheScenario) {
  // Was: exit 0 and a picture of the road without one obstacle.
  const std::string f = scenario("valid_minimal.xml").string();
  const fs::path png = tmp_ / "late.png";
  expect_bad("render " + f + " --out " + png.string() + " --step 100000", {"--step 100000", f, "time steps 0 to 120"}, {png});
  expect_bad("render " + f + " --out " + png.string() + " --step -1", {"--step -1", "time steps 0 to 120"}, {png});
  EXPECT_EQ(run("render " + f + " --out " + png.string() + " --step 120").status, 0);
  EXPECT_TRUE(fs::exists(png));
}

// ------------------------------------------------------------------ suites and usage

TEST_F(BadInputs, EvaluateTakesOneScenarioFileAsASuite) {
  // Was: the XML read as a list file ("line 1: <?xml ...?> does not exist").
  const CliRun r = run("evaluate --quiet --scenarios " + scenario("valid_minimal.xml").string() + " --method cv --out " +
                       (tmp_ / "one").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string csv = read_file(tmp_ / "one" / "results.csv");
  EXPECT_NE(csv.find("ZAM_BadInput-1_1_T-1,valid_minimal.xml,cv,"), std::string::npos) << csv;
}

TEST_F(BadInputs, ListFilePathsAreReadAgainstTheListsFolder) {
  fs::create_directories(tmp_ / "lists");
  std::ofstream(tmp_ / "lists" / "suite.txt") << "# relative to this file's folder\n"
                                              << fs::relative(scenario("valid_minimal.xml"), tmp_ / "lists").string() << "\n";
  const CliRun ok = run("evaluate --quiet --scenarios " + (tmp_ / "lists" / "suite.txt").string() + " --method cv --out " +
                        (tmp_ / "ok").string());
  EXPECT_EQ(ok.status, 0) << ok.out;
  std::ofstream(tmp_ / "lists" / "broken.txt") << "valid_minimal.xml\n";  // not beside the list
  expect_bad("evaluate --quiet --scenarios " + (tmp_ / "lists" / "broken.txt").string() + " --method cv --out " +
                 (tmp_ / "broken").string(),
             {(tmp_ / "lists" / "broken.txt").string(), "line 1", (tmp_ / "lists" / "valid_minimal.xml").string(), "does not exist"},
             {tmp_ / "broken"});
  const CliRun help = run("evaluate --help");
  EXPECT_NE(help.out.find("relative one read against the list's folder"), std::string::npos) << help.out;
}

TEST_F(BadInputs, AnUnknownPlannerIsAUsageErrorBeforeAnythingRuns) {
  // Was: evaluate ran every scenario into `error` rows (exit 1); dds-run exit 1 after 22 s with a
  // hint about domain ids; compare said "method cv: method cv:".
  const std::string f = scenario("valid_minimal.xml").string();
  const std::vector<std::string> parts = {"--planner 'nonsense': no such planner type (have: ", "sampling"};
  expect_bad("evaluate --quiet --scenarios " + f + " --method cv --planner nonsense --out " + (tmp_ / "ev").string(), parts,
             {tmp_ / "ev"});
  expect_bad("run " + f + " --method cv --planner nonsense --render " + (tmp_ / "run").string(), parts, {tmp_ / "run"});
  expect_bad("compare " + f + " --method cv --planner nonsense --out " + (tmp_ / "cmp").string(), parts, {tmp_ / "cmp"},
             {"method cv: method cv:"});
  expect_bad("dds-run " + f + " --method cv --planner nonsense --domain 151", parts, {}, {"domain id"});
}

TEST_F(BadInputs, AMethodErrorIsPrefixedOnce) {
  // A methods file whose planner type is unknown: the error comes from the method, not --planner.
  std::ofstream(tmp_ / "methods.yaml") << "methods:\n  cv:\n    planner: nowhere\n    predictor: cv\n    risk: sau\n";
  const std::string f = scenario("valid_minimal.xml").string();
  expect_bad("compare " + f + " --method cv --methods " + (tmp_ / "methods.yaml").string() + " --out " + (tmp_ / "cmp").string(),
             {(tmp_ / "methods.yaml").string() + ": method cv: planner type 'nowhere' is not available"}, {tmp_ / "cmp"},
             {"method cv: method cv:"});
}

TEST_F(BadInputs, AnUnknownPredictorTypeIsNamed) {
  // The methods file, the method and the type; evaluate stops before running anything (was: the
  // file unnamed and evaluate's `error` rows, exit 1).
  const std::string f = scenario("valid_minimal.xml").string();
  const fs::path file = kCatalogue / "yaml" / "methods_unknown_type.yaml";
  const std::string m = " --methods " + file.string();
  const std::vector<std::string> parts = {file.string() + ": method cv: predictor type 'constant_velocity_typo' is not available (have: "};
  expect_bad("evaluate --quiet --scenarios " + f + " --method cv" + m + " --out " + (tmp_ / "ev").string(), parts, {tmp_ / "ev"});
  expect_bad("run " + f + " --method cv" + m + " --render " + (tmp_ / "run").string(), parts, {tmp_ / "run"});
  expect_bad("compare " + f + " --method cv" + m + " --out " + (tmp_ / "cmp").string(), parts, {tmp_ / "cmp"},
             {"method cv: method cv:"});
  expect_bad("dds-run " + f + " --method cv --domain 151" + m, parts, {}, {"domain id"});
}

TEST_F(BadInputs, JobsMustBeAtLeastOne) {
  const std::string f = scenario("valid_minimal.xml").string();
  for (const std::string jobs : {"0", "-3", "two"}) {
    SCOPED_TRACE("--jobs " + jobs);
    const std::vector<std::string> parts = {"--jobs", "must be a whole number >= 1", "'" + jobs + "'"};
    expect_bad("evaluate --quiet --scenarios " + f + " --method cv --jobs " + jobs + " --out " + (tmp_ / "ev").string(), parts,
               {tmp_ / "ev"});
    expect_bad("generate --out " + (tmp_ / "gen").string() + " --count 1 --jobs " + jobs, parts, {tmp_ / "gen"});
    expect_bad("experiments " + (fs::path(UAP_REPO_ROOT) / "scenarios/experiments/demo.yaml").string() + " --out " +
                   (tmp_ / "xp").string() + " --jobs " + jobs,
               parts, {tmp_ / "xp"});
  }
}

TEST_F(BadInputs, AnUnknownSubcommandIsNamedAndTheKnownOnesListed) {
  // Was: "A subcommand is required".
  expect_bad("frobnicate", {"unknown sub-command 'frobnicate'", "info", "render", "evaluate", "dds-run", "eval-prediction"},
             {}, {"A subcommand is required"});
}

// ------------------------------------------------------------------ risk cases (JSON)

TEST_F(BadInputs, EveryMalformedRiskCaseIsRejected) {
  const fs::path d = kCatalogue / "risk";
  const CliRun ok = run("risk " + (d / "valid_minimal.json").string());
  ASSERT_EQ(ok.status, 0) << ok.out;
  const std::vector<std::pair<const char*, std::vector<std::string>>> cases = {
      {"bad_nan.json", {"not valid JSON", "line 9, column 56", "invalid literal"}},
      {"bad_nan_string.json", {"ego.states[1].x", "must be a number"}},
      {"bad_overflow.json", {"not valid JSON", "number overflow parsing '1e999'"}},
      {"bad_cov_not_pd.json", {"obstacles[0].prediction.members[0].modes[0].steps[1].cov", "not positive definite"}},
      {"bad_cov_asymmetric.json", {"obstacles[0].prediction.members[0].modes[0].steps[0].cov", "not symmetric"}},
      {"bad_wrong_k.json", {"obstacles[0].prediction.members[1].modes", "every member needs the same number of modes"}},
      {"bad_weights.json", {"obstacles[0].prediction.members[0]", "mode weights sum to 1.3, not 1"}},
      {"bad_negative_size.json", {"obstacles[0]", "length_m and width_m must be > 0"}},
      {"bad_missing_ego.json", {"ego", "missing"}},
      {"bad_truncated.json", {"not valid JSON", "line 6", "unexpected end of input"}},
      {"bad_empty.json", {"the file is empty: a risk case is a JSON object"}},
      {"bad_not_an_object.json", {"<root>", "must be an object"}},
  };
  for (const auto& [file, parts] : cases) {
    SCOPED_TRACE(file);
    expect_bad_case(d / file, parts);
  }
}

TEST_F(BadInputs, RiskNamesAFolderAHugeFileAndDeepNesting) {
  // Was: "unexpected end of input" for a folder.
  fs::create_directories(tmp_ / "case.json");
  expect_bad_case(tmp_ / "case.json", {"is a folder, not a JSON risk case"});
  const fs::path huge = tmp_ / "huge.json";
  std::ofstream(huge) << "{\"ego\": ";
  fs::resize_file(huge, std::uintmax_t{1} << 30);
  expect_bad_case(huge, {"the file has 1024 MiB, more than the 64 MiB"});
  const fs::path deep = tmp_ / "deep.json";
  std::ofstream(deep) << std::string(100000, '[') << std::string(100000, ']');
  expect_bad_case(deep, {"<root>", "must be an object"});
}

// ------------------------------------------------------------------ YAML: methods, plans, configs

TEST_F(BadInputs, MalformedMethodsFilesAreRejectedByEveryCommandThatReadsThem) {
  const fs::path d = kCatalogue / "yaml";
  const std::string f = scenario("valid_minimal.xml").string();
  const std::vector<std::pair<const char*, std::vector<std::string>>> cases = {
      {"methods_wrong_type.yaml", {"method 'cv'", "key 'planner_fixed'", "line 5, column 20: bad conversion"}},
      {"methods_not_a_map.yaml", {"no 'methods' map"}},
      {"methods_nested_value.yaml", {"method 'cv'", "key 'lattice'", "value is not a scalar"}},
      {"methods_unknown_key.yaml", {"method 'cv'", "key 'risc'", "unknown key (known: planner,"}},
      {"methods_bad_planner_config.yaml", {"planner_config_unknown_key.yaml", "unknown section 'horizon_ss'"}},
  };
  for (const auto& [file, p] : cases) {
    SCOPED_TRACE(file);
    std::vector<std::string> parts = p;
    // The file at fault is named: the methods file, or the planner config it points to.
    if (std::string(file) != "methods_bad_planner_config.yaml") parts.insert(parts.begin(), file);
    const std::string m = " --methods " + (d / file).string();
    expect_bad("run " + f + " --method cv" + m + " --render " + (tmp_ / "run").string(), parts, {tmp_ / "run"});
    expect_bad("compare " + f + " --method cv" + m + " --out " + (tmp_ / "cmp").string(), parts, {tmp_ / "cmp"});
    expect_bad("dds-run " + f + " --method cv --domain 151" + m, parts);
    if (std::string(file) != "methods_bad_planner_config.yaml") {  // the planner config is read by each worker's run
      expect_bad("evaluate --quiet --scenarios " + f + " --method cv" + m + " --out " + (tmp_ / "ev").string(), parts,
                 {tmp_ / "ev"});
    }
  }
}

TEST_F(BadInputs, MalformedExperimentPlansAreRejected) {
  const fs::path d = kCatalogue / "yaml";
  const std::vector<std::pair<const char*, std::vector<std::string>>> cases = {
      {"plan_unknown_key.yaml", {"tables.t", "unknown key 'rowz'"}},
      {"plan_wrong_type.yaml", {"line 3, column 22: bad conversion"}},
      {"plan_not_a_map.yaml", {"top level", "is plain text, not a map"}},
      {"plan_unknown_planner.yaml", {"tables.t.planners", "unknown planner 'nonsense'"}},
      {"plan_syntax.yaml", {"line 3, column 59", "illegal flow end"}},
  };
  for (const auto& [file, p] : cases) {
    SCOPED_TRACE(file);
    std::vector<std::string> parts = p;
    parts.insert(parts.begin(), (d / file).string());
    expect_bad("experiments " + (d / file).string() + " --quiet --out " + (tmp_ / "xp").string(), parts, {tmp_ / "xp"});
  }
  // Was: a yaml-cpp message without the file's name.
  const std::string xml = scenario("valid_minimal.xml").string();
  expect_bad("experiments " + xml + " --quiet --out " + (tmp_ / "xp").string(), {xml, "looks like XML"}, {tmp_ / "xp"});
  const fs::path deep = tmp_ / "deep.yaml";
  std::ofstream(deep) << "experiments: " << std::string(100000, '[') << std::string(100000, ']') << "\n";
  expect_bad("experiments " + deep.string() + " --quiet --out " + (tmp_ / "xp").string(), {deep.string(), "line 1"},
             {tmp_ / "xp"});
}

TEST_F(BadInputs, MalformedDdsTimeoutsAreRejectedBeforeTheNodesStart) {
  const fs::path d = kCatalogue / "yaml";
  const std::string f = scenario("valid_minimal.xml").string();
  expect_bad("dds-run " + f + " --method cv --domain 151 --config " + (d / "dds_timeouts_wrong_type.yaml").string(),
             {"dds_timeouts_wrong_type.yaml", "timeouts.startup_s", "not a number"});
  expect_bad("dds-run " + f + " --method cv --domain 151 --config " + (d / "dds_timeouts_unknown_key.yaml").string(),
             {"dds_timeouts_unknown_key.yaml", "timeouts", "unknown key 'startup'"});
}

// ------------------------------------------------------------------ model folders

TEST_F(BadInputs, BrokenModelFoldersAreRejected) {
  ASSERT_TRUE(fs::exists(kModels / "sau" / "model.yaml"));
  const std::string scen = " --scenarios " + scenario("valid_minimal.xml").string();
  const fs::path missing = tmp_ / "sau_missing_weights";
  fs::copy(kModels / "sau", missing, fs::copy_options::recursive);
  fs::remove(missing / "member_00" / "weights.pt");
  const fs::path corrupt = tmp_ / "sau_corrupt_weights";
  fs::copy(kModels / "sau", corrupt, fs::copy_options::recursive);
  std::ofstream(corrupt / "member_00" / "weights.pt", std::ios::trunc) << "PK not really a zip";
  const fs::path empty = tmp_ / "no_model";
  fs::create_directories(empty);
  for (const fs::path& m : {missing, corrupt}) {
    SCOPED_TRACE(m.filename().string());
    const std::string weights = (m / "member_00" / "weights.pt").string();
    const std::string yaml_before = read_file(m / "model.yaml");
    expect_bad("eval-prediction --quiet --model " + m.string() + scen, {weights});
    expect_bad("calibrate --quiet --model " + m.string() + scen, {weights});
    EXPECT_EQ(read_file(m / "model.yaml"), yaml_before) << "calibrate changed the model.yaml of a broken model";
    // A method that uses the folder.
    std::ofstream(tmp_ / "methods.yaml", std::ios::trunc)
        << "methods:\n  net:\n    planner: sampling\n    predictor: network\n    risk: sau\n    model: " << m.string() << "\n";
    const std::string methods = " --methods " + (tmp_ / "methods.yaml").string();
    expect_bad("run " + scenario("valid_minimal.xml").string() + " --method net" + methods, {weights});
    expect_bad("dds-run " + scenario("valid_minimal.xml").string() + " --method net --domain 151" + methods, {weights});
  }
  expect_bad("eval-prediction --quiet --model " + empty.string() + scen, {(empty / "model.yaml").string()});
}

}  // namespace
