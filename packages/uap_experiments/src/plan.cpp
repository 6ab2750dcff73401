// The experiment plan: loading and checking paper.yaml (suites, methods, tables, cases, the
// paper's figures) and the list of cells it runs.
#include "uap_experiments/experiments.hpp"

#include "experiments_internal.hpp"
#include "uap_sim/config_paths.hpp"
#include "uap_sim/methods.hpp"
#include "uap_sim/perception.hpp"
#include "uap_sampling_planner/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace uap::experiments {
namespace {

[[noreturn]] void bad(const fs::path& file, const std::string& where, const std::string& what) {
  throw std::invalid_argument(file.string() + ": " + where + ": " + what);
}

/// A misspelt key would otherwise be ignored and its default used without a word.
void only_keys(const YAML::Node& n, const fs::path& file, const std::string& where,
               std::initializer_list<const char*> keys) {
  if (!n || !n.IsMap()) return;
  for (const auto& kv : n) {
    const auto key = kv.first.as<std::string>();
    if (std::none_of(keys.begin(), keys.end(), [&](const char* k) { return key == k; })) {
      std::string known;
      for (const char* k : keys) known += (known.empty() ? "" : ", ") + std::string(k);
      bad(file, where, "unknown key '" + key + "' (known: " + known + ")");
    }
  }
}

std::vector<std::string> strings(const YAML::Node& n, const fs::path& file, const std::string& where) {
  std::vector<std::string> out;
  if (!n) return out;
  if (n.IsScalar()) return {n.as<std::string>()};
  if (!n.IsSequence()) bad(file, where, "must be a name or a list of names");
  for (const auto& x : n) out.push_back(x.as<std::string>());
  return out;
}

PaperFigures figures(const YAML::Node& n, const fs::path& file, const std::string& where) {
  PaperFigures f;
  if (!n) return f;
  if (!n.IsMap()) bad(file, where, "paper figures must be a map {sr, cr, as}");
  for (const auto& kv : n) {
    const auto key = kv.first.as<std::string>();
    double v = 0.0;
    try {
      v = kv.second.as<double>();
    } catch (const YAML::Exception&) {
      bad(file, where + "." + key, "not a number");
    }
    if (!std::isfinite(v) || v < 0.0) bad(file, where + "." + key, "must be a finite number >= 0");
    if (key == "sr") {
      f.sr = v;
    } else if (key == "cr") {
      f.cr = v;
    } else if (key == "as") {
      f.as_mps = v;
    } else {
      bad(file, where, "unknown key '" + key + "' (sr, cr, as)");
    }
  }
  return f;
}

/// `over` laid over `base`: maps merge key by key (recursively), anything else replaces.
YAML::Node overlay(const YAML::Node& base, const YAML::Node& over) {
  if (!base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    const std::string key = kv.first.as<std::string>();
    out[key] = out[key] ? overlay(out[key], kv.second) : YAML::Clone(kv.second);
  }
  return out;
}

/// " (the file looks like XML: a scenario? ...)" when the file's first character is '<', else "".
std::string xml_hint(const fs::path& file) {
  std::ifstream in(file);
  in >> std::ws;
  return in.peek() == '<' ? " (the file looks like XML: a CommonRoad scenario? an experiment plan is YAML)" : "";
}

/// A plan file, with `base: OTHER.yaml` resolved: the other plan (relative to this file's folder)
/// with this file's `experiments` laid over it (so a sample plan names only what it changes).
YAML::Node load_plan_yaml(const fs::path& file, int depth) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(file.string() + ": " + e.what() + xml_hint(file));
  }
  if (!root.IsMap()) {
    bad(file, "top level", std::string("is ") + (root.IsScalar() ? "plain text" : root.IsSequence() ? "a list" : "empty") +
                               ", not a map: an experiment plan is YAML with an `experiments:` map (scenarios/experiments/paper.yaml)" +
                               xml_hint(file));
  }
  only_keys(root, file, "top level", {"base", "experiments"});
  const YAML::Node base = root["base"];
  if (!base) return root;
  if (depth >= 4) bad(file, "base", "plans based on plans more than 4 deep (a cycle?)");
  const std::string base_name = base.IsScalar() ? base.Scalar() : "";
  const fs::path base_file = file.parent_path() / base_name;
  std::error_code ec;
  // An empty name (`base: !x`, found by fuzz_experiment_plan) names the folder, which yaml-cpp reads
  // into a bare "basic_filebuf::underflow error": check that the base is a file first.
  if (base_name.empty() || !fs::is_regular_file(base_file, ec)) {
    bad(file, "base", "'" + base_name + "' is not a plan file in " +
                          (file.parent_path().empty() ? std::string("this folder") : file.parent_path().string()));
  }
  if (base_file.parent_path().lexically_normal() != file.parent_path().lexically_normal()) {
    // relative paths inside a plan are read against the file given on the command line
    bad(file, "base", "must name a plan in the same folder, got " + base_name);
  }
  YAML::Node merged;
  merged["experiments"] = overlay(load_plan_yaml(base_file, depth + 1)["experiments"], root["experiments"]);
  return merged;
}

}  // namespace

namespace detail {

// A path of the plan: absolute, else relative to the plan file's folder.
fs::path relative_to(const fs::path& base_file, const std::string& p) {
  const fs::path path(p);
  return path.is_absolute() ? path : base_file.parent_path() / path;
}

// Evenly spread pick of q of the n scenarios (all when q >= n).
std::vector<fs::path> spread(const std::vector<fs::path>& all, int q) {
  if (q <= 0 || static_cast<std::size_t>(q) >= all.size()) return all;
  std::vector<fs::path> out;
  for (int i = 0; i < q; ++i) out.push_back(all[static_cast<std::size_t>(i) * all.size() / static_cast<std::size_t>(q)]);
  return out;
}

std::string fmt(double v, const char* f) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string paper_cell(double v, const char* f) { return v < 0.0 ? "–" : fmt(v, f); }

}  // namespace detail

using detail::relative_to;

fs::path ExperimentCell::dir(const fs::path& out, bool quick) const {
  return out / (quick ? "cells-quick" : "cells") / suite / perception / planner / method;
}

namespace {

ExperimentPlan read_experiment_plan(const fs::path& file) {
  const YAML::Node root = load_plan_yaml(file, 0);
  const YAML::Node top = root["experiments"];
  if (!top || !top.IsMap()) bad(file, "experiments", "missing (the plan's top-level map)");
  only_keys(top, file, "experiments",
            {"methods_file", "bootstrap_samples", "bootstrap_seed", "lattice", "suites", "tables", "prediction", "cases"});
  ExperimentPlan plan;
  plan.file = file;
  if (top["methods_file"]) plan.methods_file = relative_to(file, top["methods_file"].as<std::string>());
  if (top["bootstrap_samples"]) plan.bootstrap_samples = top["bootstrap_samples"].as<int>();
  if (top["bootstrap_seed"]) plan.bootstrap_seed = top["bootstrap_seed"].as<std::uint64_t>();
  if (plan.bootstrap_samples < 100) bad(file, "experiments.bootstrap_samples", "must be >= 100");
  if (top["lattice"]) {
    plan.lattice = top["lattice"].as<std::string>();
    try {
      (void)planning::sampling_planner_preset(plan.lattice);
    } catch (const std::invalid_argument& e) {
      bad(file, "experiments.lattice", e.what());
    }
  }

  const YAML::Node suites = top["suites"];
  if (!suites || !suites.IsMap() || suites.size() == 0) bad(file, "experiments.suites", "missing or empty");
  for (const auto& kv : suites) {
    ExperimentSuite s;
    s.name = kv.first.as<std::string>();
    const std::string where = "suites." + s.name;
    const YAML::Node n = kv.second;
    if (!n.IsMap()) bad(file, where, "must be a map");
    only_keys(n, file, where, {"scenarios", "generate", "split", "optional", "quick_count", "every"});
    if (n["scenarios"]) s.scenarios = relative_to(file, n["scenarios"].as<std::string>());
    if (const YAML::Node g = n["generate"]) {
      s.generate = true;
      only_keys(g, file, where + ".generate", {"count", "seed"});
      s.count = g["count"].as<int>(0);
      s.seed = g["seed"].as<std::uint64_t>(0);
      if (s.count < 1) bad(file, where + ".generate.count", "must be >= 1");
    }
    if (s.generate == !s.scenarios.empty()) bad(file, where, "needs exactly one of 'scenarios' and 'generate'");
    s.split = n["split"].as<std::string>("");
    if (!s.split.empty() && s.split != "train" && s.split != "validation" && s.split != "test") {
      bad(file, where + ".split", "'" + s.split + "' is not train, validation or test");
    }
    s.optional = n["optional"].as<bool>(false);
    s.quick_count = n["quick_count"].as<int>(s.quick_count);
    s.every = n["every"].as<int>(1);
    if (s.every < 1) bad(file, where + ".every", "must be >= 1");
    plan.suites.push_back(s);
  }

  const sim::MethodRegistry methods =
      sim::MethodRegistry::load(plan.methods_file.empty() ? sim::MethodRegistry::default_file() : plan.methods_file);
  const std::vector<std::string> planners = sim::planner_types();
  const std::vector<std::string> presets = sim::perception_preset_names(sim::default_config_path("perception.yaml"));
  const YAML::Node tables = top["tables"];
  if (!tables || !tables.IsSequence() || tables.size() == 0) bad(file, "experiments.tables", "missing or empty");
  std::set<std::string> names;
  for (const auto& n : tables) {
    ExperimentTable t;
    t.name = n["name"].as<std::string>("");
    if (t.name.empty()) bad(file, "tables", "a table without a name");
    if (!names.insert(t.name).second) bad(file, "tables." + t.name, "name used twice");
    const std::string where = "tables." + t.name;
    only_keys(n, file, where, {"name", "title", "suites", "planners", "perceptions", "quick", "paper_suite", "rows"});
    t.title = n["title"].as<std::string>(t.name);
    t.suites = strings(n["suites"], file, where + ".suites");
    t.planners = strings(n["planners"], file, where + ".planners");
    t.perceptions = strings(n["perceptions"], file, where + ".perceptions");
    if (t.planners.empty()) t.planners = {"sampling"};
    if (t.perceptions.empty()) t.perceptions = {"ideal"};
    t.in_quick = n["quick"].as<bool>(true);
    for (const auto& s : t.suites) {
      if (std::none_of(plan.suites.begin(), plan.suites.end(), [&](const ExperimentSuite& x) { return x.name == s; })) {
        bad(file, where + ".suites", "unknown suite '" + s + "'");
      }
    }
    if (t.suites.empty()) bad(file, where + ".suites", "missing");
    t.paper_suite = n["paper_suite"].as<std::string>(t.suites.front());
    if (std::find(t.suites.begin(), t.suites.end(), t.paper_suite) == t.suites.end()) {
      bad(file, where + ".paper_suite", "'" + t.paper_suite + "' is not one of the table's suites");
    }
    for (const auto& p : t.planners) {
      if (std::find(planners.begin(), planners.end(), p) == planners.end()) bad(file, where + ".planners", "unknown planner '" + p + "'");
    }
    for (const auto& p : t.perceptions) {
      if (std::find(presets.begin(), presets.end(), p) == presets.end()) {
        bad(file, where + ".perceptions", "unknown perception preset '" + p + "'");
      }
    }
    const YAML::Node rows = n["rows"];
    if (!rows || !rows.IsSequence() || rows.size() == 0) bad(file, where + ".rows", "missing or empty");
    for (const auto& r : rows) {
      ExperimentRow row;
      row.method = r["method"].as<std::string>("");
      row.label = r["label"].as<std::string>(row.method);
      const std::string rw = where + ".rows." + row.label;
      only_keys(r, file, rw, {"method", "label", "paper"});
      if (row.method.empty()) bad(file, rw, "no method");
      try {
        (void)methods.spec(row.method);
      } catch (const std::exception& e) {
        bad(file, rw, e.what());
      }
      if (const YAML::Node p = r["paper"]; p && p.IsSequence()) {
        if (p.size() != t.perceptions.size()) bad(file, rw + ".paper", "needs one {sr, cr, as} per perception preset");
        for (std::size_t i = 0; i < p.size(); ++i) row.paper_by_perception.push_back(figures(p[i], file, rw + ".paper"));
        row.paper = row.paper_by_perception.front();
      } else {
        row.paper = figures(p, file, rw + ".paper");
        row.paper_by_perception.assign(t.perceptions.size(), PaperFigures{});
        row.paper_by_perception.front() = row.paper;
      }
      t.rows.push_back(row);
    }
    plan.tables.push_back(t);
  }
  std::set<std::string> suite_names;
  for (const auto& s : plan.suites) suite_names.insert(s.name);
  if (const YAML::Node p = top["prediction"]) {
    PredictionTableSpec t;
    if (!p.IsMap()) bad(file, "prediction", "must be a map {models, suites, paper}");
    only_keys(p, file, "prediction", {"name", "title", "models", "suites", "paper"});
    t.name = p["name"].as<std::string>(t.name);
    t.title = p["title"].as<std::string>(t.title);
    for (const auto& m : strings(p["models"], file, "prediction.models")) {
      t.models.push_back(relative_to(file, m));
      if (!fs::exists(t.models.back() / "model.yaml")) bad(file, "prediction.models", t.models.back().string() + ": no model.yaml");
    }
    if (!p["suites"] || !p["suites"].IsSequence()) bad(file, "prediction.suites", "must be a list of {suite, stride, max_samples_per_scenario}");
    for (const auto& n : p["suites"]) {
      PredictionSuiteSpec q;
      q.suite = n["suite"].as<std::string>("");
      only_keys(n, file, "prediction.suites." + q.suite, {"suite", "stride", "max_samples_per_scenario"});
      q.stride_steps = n["stride"].as<int>(q.stride_steps);
      q.max_samples_per_scenario = n["max_samples_per_scenario"].as<int>(0);
      if (!suite_names.count(q.suite)) bad(file, "prediction.suites", "unknown suite '" + q.suite + "'");
      if (q.stride_steps < 1 || q.max_samples_per_scenario < 0) bad(file, "prediction.suites." + q.suite, "needs stride >= 1 and max_samples_per_scenario >= 0");
      t.suites.push_back(q);
    }
    if (const YAML::Node pp = p["paper"]) {
      for (const auto& kv : pp) {
        std::vector<std::pair<std::string, double>> vals;
        for (const auto& mv : kv.second) vals.emplace_back(mv.first.as<std::string>(), mv.second.as<double>());
        t.paper.emplace_back(kv.first.as<std::string>(), vals);
      }
    }
    plan.prediction = t;
  }
  if (const YAML::Node cs = top["cases"]) {
    if (!cs.IsSequence()) bad(file, "cases", "must be a list");
    for (const auto& n : cs) {
      ExperimentCase c;
      c.name = n["name"].as<std::string>("");
      const std::string where = "cases." + c.name;
      if (c.name.empty()) bad(file, "cases", "every case needs a name");
      only_keys(n, file, where, {"name", "title", "suite", "scenario", "select", "methods", "planner", "perception"});
      c.title = n["title"].as<std::string>(c.name);
      c.suite = n["suite"].as<std::string>("");
      if (!suite_names.count(c.suite)) bad(file, where + ".suite", "unknown suite '" + c.suite + "'");
      c.scenario = n["scenario"].as<std::string>("");
      if (const YAML::Node sel = n["select"]) {
        only_keys(sel, file, where + ".select", {"succeeds", "fails"});
        c.succeeds = sel["succeeds"].as<std::string>("");
        c.fails = strings(sel["fails"], file, where + ".select.fails");
      }
      if (c.scenario.empty() == c.succeeds.empty()) bad(file, where, "needs exactly one of 'scenario' and 'select: {succeeds, fails}'");
      c.methods = strings(n["methods"], file, where + ".methods");
      c.planner = n["planner"].as<std::string>(c.planner);
      c.perception = n["perception"].as<std::string>(c.perception);
      if (std::find(presets.begin(), presets.end(), c.perception) == presets.end()) {
        bad(file, where + ".perception", "unknown perception preset '" + c.perception + "'");
      }
      // spec's message names the methods file only: say which plan and case asked (found by fuzz_experiment_plan)
      const auto known = [&](const std::string& method, const std::string& key) {
        try {
          (void)methods.spec(method);
        } catch (const std::invalid_argument& e) {
          bad(file, where + "." + key, e.what());
        }
      };
      for (const auto& m : c.methods) known(m, "methods");
      if (!c.succeeds.empty()) known(c.succeeds, "select.succeeds");
      for (const auto& m : c.fails) known(m, "select.fails");
      plan.cases.push_back(c);
    }
  }
  return plan;
}

}  // namespace

ExperimentPlan load_experiment_plan(const fs::path& file) {
  try {
    return read_experiment_plan(file);
  } catch (const YAML::Exception& e) {
    // A value of the wrong type (yaml-cpp's "bad conversion" at its line and column).
    throw std::invalid_argument(file.string() + ": " + e.what());
  }
}

std::vector<ExperimentCell> experiment_cells(const ExperimentPlan& plan) {
  std::vector<ExperimentCell> out;
  std::set<std::string> seen;
  for (const auto& t : plan.tables) {
    for (const auto& r : t.rows) {
      for (const auto& s : t.suites) {
        for (const auto& p : t.planners) {
          for (const auto& q : t.perceptions) {
            ExperimentCell c{s, r.method, p, q};
            if (seen.insert(s + "/" + q + "/" + p + "/" + r.method).second) out.push_back(c);
          }
        }
      }
    }
  }
  return out;
}


}  // namespace uap::experiments
