// The harness of the end-to-end CLI tests: runs the `uap` binary under test (UAP_BINARY) with a shell
// command line and collects its output and exit status, reads the files it wrote, and gives a test
// suite one dataset made by `uap generate`.
#pragma once

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>
#include <sys/wait.h>
#include <unistd.h>

namespace uap::tools::testing {

struct CliRun {
  int status = -1;  ///< exit status, -1 when it did not exit normally
  std::string out;  ///< stdout, and stderr too unless left out
};

/// `uap ARGS`; with_stderr = false drops stderr (e.g. to parse JSON from stdout alone).
inline CliRun run(const std::string& args, bool with_stderr = true) {
  const std::string cmd = std::string(UAP_BINARY) + " " + args + (with_stderr ? " 2>&1" : " 2>/dev/null");
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

/// The whole content of a file ("" when it cannot be read).
inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A CSV with the named columns removed from every row, the header included (quoted fields keep
/// their commas).
inline std::string without_csv_columns(const std::string& csv, const std::set<std::string>& drop) {
  std::istringstream in(csv);
  std::string line, out;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::string cur;
    bool quoted = false;
    for (const char c : line) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) {
        f.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    f.push_back(cur);
    if (keep.empty()) {
      for (const auto& name : f) keep.push_back(drop.count(name) == 0);
    }
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (i >= keep.size() || keep[i]) out += f[i] + ",";
    }
    out += "\n";
  }
  return out;
}

/// The timing columns of results.csv and steps.csv (the only ones that may differ between runs).
inline const std::set<std::string> kTimingColumns = {"plan_ms_mean", "plan_ms_max", "plan_ms"};

/// A Markdown text with the column named `name` removed from every table (found by its header).
inline std::string without_md_column(const std::string& md, const std::string& name) {
  std::istringstream in(md);
  std::string line, out;
  int drop = -1;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] != '|') {
      drop = -1;
      out += line + "\n";
      continue;
    }
    std::vector<std::string> cells;
    std::size_t from = 1;
    for (std::size_t bar; (bar = line.find('|', from)) != std::string::npos; from = bar + 1) {
      cells.push_back(line.substr(from, bar - from));
    }
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (cells[i] == " " + name + " ") drop = static_cast<int>(i);
    }
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (static_cast<int>(i) != drop) out += "|" + cells[i];
    }
    out += "|\n";
  }
  return out;
}

/// A copy of the shipped methods file in `dir` (DIR/methods.yaml) whose methods all give the refiner
/// a CPU-time budget no solve reaches. The refiner stops Ipopt at 0.15 s of CPU time by default; on a
/// slow build (the sanitizers' run takes 3-5 times as long per solve) a solve near that budget ends
/// differently from run to run, and two runs then differ for a reason that is not the one under test.
inline std::filesystem::path methods_without_cpu_budget(const std::filesystem::path& dir) {
  const std::filesystem::path root(UAP_REPO_ROOT);
  std::string refiner = read_file(root / "packages/uap_refiner/config/refiner.yaml");
  const std::string key = "max_cpu_time_s: 0.0";
  const std::size_t at = refiner.find(key);
  if (at == std::string::npos) throw std::runtime_error("refiner.yaml: no '" + key + "'");
  refiner.replace(at, key.size(), "max_cpu_time_s: 1000.0");
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "refiner.yaml") << refiner;
  YAML::Node methods = YAML::LoadFile((root / "scenarios/experiments/methods.yaml").string());
  for (auto m : methods["methods"]) m.second["refiner_config"] = (dir / "refiner.yaml").string();
  std::ofstream(dir / "methods.yaml") << YAML::Dump(methods) << '\n';
  return dir / "methods.yaml";
}

/// A copy of the experiment plan `plan` in `dir` (DIR/plan.yaml, the paths it holds relative to its
/// folder made absolute: suites' scenario folders, Table 1's models) that reads
/// methods_without_cpu_budget(dir).
inline std::filesystem::path plan_without_cpu_budget(const std::filesystem::path& plan, const std::filesystem::path& dir) {
  YAML::Node p = YAML::LoadFile(plan.string());
  if (p["base"]) throw std::runtime_error(plan.string() + ": a plan with a base is not copied here");
  const auto absolute = [&](YAML::Node n) {
    const std::filesystem::path path(n.as<std::string>());
    if (path.is_relative()) n = (plan.parent_path() / path).lexically_normal().string();
  };
  for (auto s : p["experiments"]["suites"]) {
    if (s.second["scenarios"]) absolute(s.second["scenarios"]);
  }
  if (p["experiments"]["prediction"] && p["experiments"]["prediction"]["models"].IsSequence()) {
    YAML::Node models = p["experiments"]["prediction"]["models"];
    for (std::size_t i = 0; i < models.size(); ++i) absolute(models[i]);
  }
  p["experiments"]["methods_file"] = methods_without_cpu_budget(dir).string();
  std::ofstream(dir / "plan.yaml") << YAML::Dump(p) << '\n';
  return dir / "plan.yaml";
}

/// Writes a small experiment plan to `plan`: one suite of the scenarios in `scenarios` (its first
/// `quick_count` with --quick), one table `t` with the rows CV (cv) and Oracle (oracle), both
/// planners, the given perception presets (a YAML list); its methods are the shipped ones without the
/// refiner's CPU-time budget (methods_without_cpu_budget, in the plan's folder).
inline void write_small_plan(const std::filesystem::path& plan, const std::filesystem::path& scenarios,
                             int quick_count, const std::string& perceptions = "[ideal]") {
  const std::filesystem::path methods = methods_without_cpu_budget(plan.parent_path() / "methods");
  std::ofstream out(plan);
  out << "experiments:\n"
      << "  methods_file: " << methods.string() << "\n"
      << "  bootstrap_samples: 200\n"
      << "  suites:\n"
      << "    gen: {scenarios: " << scenarios.string() << ", quick_count: " << quick_count << "}\n"
      << "  tables:\n"
      << "    - name: t\n"
      << "      suites: [gen]\n"
      << "      planners: [sampling, refined]\n"
      << "      perceptions: " << perceptions << "\n"
      << "      rows:\n"
      << "        - {label: CV, method: cv}\n"
      << "        - {label: Oracle, method: oracle}\n";
}

/// A test suite whose tests share one dataset, made by `uap generate --out DIR/gen ARGS` before the first
/// test; DIR is a fresh temporary folder STEM_<pid>, removed after the last test. The suite class derives
/// from GeneratedDataset<itself> and declares STEM and ARGS as public `static constexpr const char* kStem,
/// kGenerateArgs`.
template <class Suite>
class GeneratedDataset : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                     (std::string(Suite::kStem) + "_" + std::to_string(::getpid())));
    std::filesystem::remove_all(*dir_);
    const CliRun r = run("generate --out " + gen().string() + " " + Suite::kGenerateArgs);
    ASSERT_EQ(r.status, 0) << r.out;
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
  }
  /// The generated scenarios, their solutions, split.json and manifest.csv.
  static std::filesystem::path gen() { return *dir_ / "gen"; }

  static inline std::filesystem::path* dir_ = nullptr;
};

}  // namespace uap::tools::testing
