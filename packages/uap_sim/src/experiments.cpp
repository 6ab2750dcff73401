// The experiment plan: loading and checking paper.yaml, the cell list, resumable / sharded runs,
// bootstrap intervals and the per-table Markdown + CSV files.
#include "uap_sim/experiments.hpp"

#include "uap_sim/config_paths.hpp"
#include "uap_sim/evaluation.hpp"
#include "uap_sim/generator.hpp"
#include "uap_sim/methods.hpp"
#include "uap_sim/perception.hpp"
#include "uap_sim/prediction_memo.hpp"
#include "uap_sim/cases.hpp"
#include "uap_prediction/constant_velocity.hpp"
#include "uap_prediction/metrics.hpp"
#include "uap_prediction/network_predictor.hpp"

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace uap::sim {
namespace {

[[noreturn]] void bad(const fs::path& file, const std::string& where, const std::string& what) {
  throw std::invalid_argument(file.string() + ": " + where + ": " + what);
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

std::string fmt(double v, const char* f = "%.3f") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string paper_cell(double v, const char* f = "%.3f") { return v < 0.0 ? "–" : fmt(v, f); }

}  // namespace

fs::path ExperimentCell::dir(const fs::path& out, bool quick) const {
  return out / (quick ? "cells-quick" : "cells") / suite / perception / planner / method;
}

ExperimentPlan load_experiment_plan(const fs::path& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(file.string() + ": " + e.what());
  }
  const YAML::Node top = root["experiments"];
  if (!top || !top.IsMap()) bad(file, "experiments", "missing (the plan's top-level map)");
  ExperimentPlan plan;
  plan.file = file;
  if (top["methods_file"]) plan.methods_file = relative_to(file, top["methods_file"].as<std::string>());
  if (top["bootstrap_samples"]) plan.bootstrap_samples = top["bootstrap_samples"].as<int>();
  if (top["bootstrap_seed"]) plan.bootstrap_seed = top["bootstrap_seed"].as<std::uint64_t>();
  if (plan.bootstrap_samples < 100) bad(file, "experiments.bootstrap_samples", "must be >= 100");

  const YAML::Node suites = top["suites"];
  if (!suites || !suites.IsMap() || suites.size() == 0) bad(file, "experiments.suites", "missing or empty");
  for (const auto& kv : suites) {
    ExperimentSuite s;
    s.name = kv.first.as<std::string>();
    const std::string where = "suites." + s.name;
    const YAML::Node n = kv.second;
    if (!n.IsMap()) bad(file, where, "must be a map");
    if (n["scenarios"]) s.scenarios = relative_to(file, n["scenarios"].as<std::string>());
    if (const YAML::Node g = n["generate"]) {
      s.generate = true;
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
    plan.suites.push_back(s);
  }

  const MethodRegistry methods =
      MethodRegistry::load(plan.methods_file.empty() ? MethodRegistry::default_file() : plan.methods_file);
  const std::vector<std::string> planners = planner_types();
  const std::vector<std::string> presets = perception_preset_names(default_config_path("perception.yaml"));
  const YAML::Node tables = top["tables"];
  if (!tables || !tables.IsSequence() || tables.size() == 0) bad(file, "experiments.tables", "missing or empty");
  std::set<std::string> names;
  for (const auto& n : tables) {
    ExperimentTable t;
    t.name = n["name"].as<std::string>("");
    if (t.name.empty()) bad(file, "tables", "a table without a name");
    if (!names.insert(t.name).second) bad(file, "tables." + t.name, "name used twice");
    const std::string where = "tables." + t.name;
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
      c.title = n["title"].as<std::string>(c.name);
      c.suite = n["suite"].as<std::string>("");
      if (!suite_names.count(c.suite)) bad(file, where + ".suite", "unknown suite '" + c.suite + "'");
      c.scenario = n["scenario"].as<std::string>("");
      if (const YAML::Node sel = n["select"]) {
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
      for (const auto& m : c.methods) (void)methods.spec(m);
      if (!c.succeeds.empty()) (void)methods.spec(c.succeeds);
      for (const auto& m : c.fails) (void)methods.spec(m);
      plan.cases.push_back(c);
    }
  }
  return plan;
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

CellFigures cell_figures(const std::vector<ScenarioResult>& all, int samples, std::uint64_t seed) {
  std::vector<const ScenarioResult*> rs;
  for (const auto& r : all) {
    if (r.outcome != "error" && r.outcome != "skipped") rs.push_back(&r);
  }
  CellFigures f;
  f.n = static_cast<int>(rs.size());
  if (rs.empty()) return f;
  const auto stats = [&](const std::vector<std::size_t>* pick, double& sr, double& cr, double& as) {
    const std::size_t n = rs.size();
    double s = 0.0, c = 0.0, v = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const ScenarioResult& r = *rs[pick != nullptr ? (*pick)[i] : i];
      s += r.outcome == "success" ? 1.0 : 0.0;
      c += (r.outcome == "collision" || r.outcome == "off_road") ? 1.0 : 0.0;
      v += r.mean_speed_mps;
    }
    sr = s / static_cast<double>(n), cr = c / static_cast<double>(n), as = v / static_cast<double>(n);
  };
  stats(nullptr, f.sr, f.cr, f.as_mps);
  double plan_sum = 0.0;
  int plan_n = 0;
  for (const auto* r : rs) plan_sum += r->plan_ms_mean * r->steps, plan_n += r->steps;
  f.plan_ms_mean = plan_n > 0 ? plan_sum / plan_n : 0.0;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> u(0, rs.size() - 1);
  std::vector<double> srs, crs, ass;
  std::vector<std::size_t> pick(rs.size());
  for (int b = 0; b < samples; ++b) {
    for (auto& i : pick) i = u(rng);
    double sr = 0, cr = 0, as = 0;
    stats(&pick, sr, cr, as);
    srs.push_back(sr), crs.push_back(cr), ass.push_back(as);
  }
  const auto pct = [](std::vector<double>& v, double q) {
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
  };
  f.sr_lo = pct(srs, 0.025), f.sr_hi = pct(srs, 0.975);
  f.cr_lo = pct(crs, 0.025), f.cr_hi = pct(crs, 0.975);
  f.as_lo = pct(ass, 0.025), f.as_hi = pct(ass, 0.975);
  return f;
}

namespace {

std::vector<fs::path> suite_scenarios(const ExperimentSuite& s, const ExperimentOptions& o, std::ostream& log,
                                      bool& present) {
  present = true;
  fs::path source = s.scenarios;
  if (s.generate) {
    // --quick generates a small dataset with the same seed (5 per test scenario, split 3:1:1)
    // instead of the whole suite; its scenarios are spread over every kind as the full suite's
    const int count = o.quick ? std::max(5, 5 * s.quick_count) : s.count;
    source = o.out / "suites" / (o.quick ? s.name + "-quick" : s.name);
    if (!fs::exists(source / "split.json") && o.tables_only) return {};  // nothing is computed
    if (!fs::exists(source / "split.json")) {
      log << "experiments: generating suite " << s.name << " (" << count << " scenarios, seed " << s.seed << ")\n";
      DatasetRequest req;
      req.out = source;
      req.count = count;
      req.seed = s.seed;
      req.jobs = std::max(1, o.jobs);
      (void)generate_dataset(req, o.progress ? &log : nullptr);
    }
  } else if (!fs::exists(source)) {
    if (s.optional) {
      present = false;
      return {};
    }
    throw std::runtime_error("suite " + s.name + ": " + source.string() + " does not exist");
  }
  std::vector<fs::path> files;
  if (!s.split.empty()) {
    const fs::path split_file = source / "split.json";
    std::ifstream in(split_file);
    if (!in) throw std::runtime_error("suite " + s.name + ": cannot read " + split_file.string());
    nlohmann::json j;
    try {
      in >> j;
    } catch (const std::exception& e) {
      throw std::runtime_error(split_file.string() + ": " + e.what());
    }
    if (!j.contains(s.split) || !j[s.split].is_array()) {
      throw std::runtime_error(split_file.string() + ": no list '" + s.split + "'");
    }
    for (const auto& f : j[s.split]) files.push_back(source / f.get<std::string>());
    std::sort(files.begin(), files.end());
  } else {
    files = list_scenarios(source);
  }
  return o.quick ? spread(files, s.quick_count) : files;
}

// tables/<name>.md and .csv (tables-quick/ under --quick), atomically.
void save_table(const ExperimentOptions& o, const std::string& name, const std::string& md, const std::string& csv,
                ExperimentReport& report) {
  const fs::path dir = o.out / (o.quick ? "tables-quick" : "tables");
  fs::create_directories(dir);
  write_file_atomically(dir / (name + ".md"), md);
  write_file_atomically(dir / (name + ".csv"), csv);
  report.tables.push_back(dir / (name + ".md"));
  report.tables.push_back(dir / (name + ".csv"));
}

void write_table(const ExperimentPlan& plan, const ExperimentTable& t, const ExperimentOptions& o,
                 const std::map<std::string, bool>& suite_present, ExperimentReport& report) {
  std::ostringstream md, csv;
  md << "# " << t.title << "\n\n";
  md << "SR / CR / AS (m/s) with 95 % bootstrap intervals over scenarios (" << plan.bootstrap_samples
     << " resamples); plan ms = mean planning cycle (prediction + planning); paper = the paper's figures.";
  if (o.quick) md << " **Quick run** (a few scenarios per suite): the figures are not the experiment's.";
  md << "\n\n";
  csv << "table,row,method,suite,planner,perception,n,sr,sr_lo,sr_hi,cr,cr_lo,cr_hi,as_mps,as_lo,as_hi,plan_ms_mean,"
         "paper_sr,paper_cr,paper_as\n";
  for (const auto& suite : t.suites) {
    const auto present = suite_present.find(suite);
    for (std::size_t qi = 0; qi < t.perceptions.size(); ++qi) {
      const std::string& perception = t.perceptions[qi];
      md << "## suite " << suite << ", perception " << perception << "\n\n";
      if (present != suite_present.end() && !present->second) {
        md << "(suite not present on this machine)\n\n";
        continue;
      }
      md << "| row | planner | n | SR | CR | AS | plan ms | paper SR | paper CR | paper AS |\n";
      md << "|---|---|---|---|---|---|---|---|---|---|\n";
      for (const auto& row : t.rows) {
        // the paper's figures belong to its own benchmark: shown beside paper_suite only
        const PaperFigures paper = suite == t.paper_suite ? row.paper_by_perception[qi] : PaperFigures{};
        for (const auto& planner : t.planners) {
          const ExperimentCell cell{suite, row.method, planner, perception};
          const fs::path results = cell.dir(o.out, o.quick) / "results.csv";
          md << "| " << row.label << " | " << planner << " | ";
          if (!fs::exists(results)) {
            md << "– | not run yet | | | | " << paper_cell(paper.sr) << " | " << paper_cell(paper.cr) << " | "
               << paper_cell(paper.as_mps, "%.2f") << " |\n";
            continue;
          }
          const CellFigures f = cell_figures(read_results_csv(results), plan.bootstrap_samples, plan.bootstrap_seed);
          md << f.n << " | " << fmt(f.sr) << " [" << fmt(f.sr_lo) << ", " << fmt(f.sr_hi) << "] | " << fmt(f.cr) << " ["
             << fmt(f.cr_lo) << ", " << fmt(f.cr_hi) << "] | " << fmt(f.as_mps, "%.2f") << " [" << fmt(f.as_lo, "%.2f")
             << ", " << fmt(f.as_hi, "%.2f") << "] | " << fmt(f.plan_ms_mean, "%.1f") << " | " << paper_cell(paper.sr)
             << " | " << paper_cell(paper.cr) << " | " << paper_cell(paper.as_mps, "%.2f") << " |\n";
          csv << t.name << ",\"" << row.label << "\"," << row.method << ',' << suite << ',' << planner << ','
              << perception << ',' << f.n << ',' << fmt(f.sr, "%.4f") << ',' << fmt(f.sr_lo, "%.4f") << ','
              << fmt(f.sr_hi, "%.4f") << ',' << fmt(f.cr, "%.4f") << ',' << fmt(f.cr_lo, "%.4f") << ','
              << fmt(f.cr_hi, "%.4f") << ',' << fmt(f.as_mps, "%.4f") << ',' << fmt(f.as_lo, "%.4f") << ','
              << fmt(f.as_hi, "%.4f") << ',' << fmt(f.plan_ms_mean, "%.3f") << ',' << paper_cell(paper.sr) << ','
              << paper_cell(paper.cr) << ',' << paper_cell(paper.as_mps) << '\n';
        }
      }
      md << "\n";
    }
  }
  save_table(o, t.name, md.str(), csv.str(), report);
}

namespace pr = uap::prediction;

nlohmann::json metrics_json(const std::string& name, int members, int modes, const pr::PredictionMetrics& m) {
  return {{"name", name}, {"members", members}, {"modes", modes}, {"samples", m.samples}, {"ade", m.ade}, {"fde", m.fde},
          {"nll", m.nll}, {"wade", m.wade}, {"wfde", m.wfde}, {"wnll", m.wnll}, {"min_ade", m.min_ade},
          {"min_fde", m.min_fde}, {"min_nll", m.min_nll}, {"inside_1sigma", m.inside_1sigma},
          {"inside_2sigma", m.inside_2sigma}, {"mode_entropy", m.mode_entropy}};
}

const std::vector<std::string> kTable1Metrics{"ade", "fde", "nll", "wade", "wfde", "wnll", "min_ade", "min_fde", "min_nll"};

// Table 1: CV and every model on each suite (uap eval-prediction's metrics); each suite's rows are
// kept in prediction/<suite>.json and reused.
void write_prediction_table(const PredictionTableSpec& t, const ExperimentOptions& o,
                            const std::map<std::string, std::vector<fs::path>>& scenarios,
                            const std::map<std::string, bool>& present, std::ostream& log, ExperimentReport& report) {
  const fs::path cache_dir = o.out / (o.quick ? "prediction-quick" : "prediction");
  std::ostringstream md, csv;
  md << "# " << t.title << "\n\n";
  md << "Prediction metrics over a 3 s horizon (uap eval-prediction): ADE / FDE of the mixture mean (ensembles: the "
        "averaged trajectory), NLL of the mixture; w* = weighted over members x modes, min* = best of them; in 1σ / 2σ = "
        "ground truth inside the ellipses (Gaussian: 0.393 / 0.865); H(w) = mode-weight entropy. The paper's rows are "
        "its own dataset's (beside the first suite).";
  if (o.quick) md << " **Quick run**: the figures are not the experiment's.";
  md << "\n\n";
  csv << "table,suite,row,members,modes,samples";
  for (const auto& k : kTable1Metrics) csv << ',' << k;
  csv << ",inside_1sigma,inside_2sigma,mode_entropy\n";
  for (std::size_t si = 0; si < t.suites.size(); ++si) {
    const PredictionSuiteSpec& q = t.suites[si];
    md << "## suite " << q.suite << " (every " << q.stride_steps << " steps";
    if (q.max_samples_per_scenario > 0) md << ", at most " << q.max_samples_per_scenario << " samples per scenario";
    md << ")\n\n";
    const auto here = present.find(q.suite);
    if (here == present.end() || !here->second) {
      md << "(suite not present on this machine)\n\n";
      continue;
    }
    const fs::path cache = cache_dir / (q.suite + ".json");
    nlohmann::json rows = nlohmann::json::array();
    if (!fs::exists(cache) && o.tables_only) {
      md << "(not computed yet)\n\n";
      continue;
    }
    if (fs::exists(cache)) {
      std::ifstream in(cache);
      try {
        rows = nlohmann::json::parse(in)["rows"];
      } catch (const std::exception& e) {
        throw std::runtime_error(cache.string() + ": " + e.what() + " (delete it to recompute)");
      }
    } else {
      const std::vector<fs::path>& files = scenarios.at(q.suite);
      log << "experiments: Table 1 on suite " << q.suite << " (" << files.size() << " scenarios, " << t.models.size()
          << " models)\n";
      pr::PredictionEvalConfig cfg;
      cfg.stride_steps = q.stride_steps;
      cfg.max_samples_per_scenario = q.max_samples_per_scenario;
      rows.push_back(metrics_json("CV", 1, 1,
                                  pr::evaluate_predictions(
                                      files, [](const scenario::Scenario&) { return std::make_unique<pr::ConstantVelocityPredictor>(); },
                                      cfg)));
      for (const fs::path& dir : t.models) {
        const auto model = pr::Ensemble::load(dir);
        const pr::PredictionMetrics m = pr::evaluate_predictions(
            files,
            [model](const scenario::Scenario& sc) {
              return std::make_unique<pr::NetworkPredictor>(model, pr::MapSegments::from_scenario(sc));
            },
            cfg);
        rows.push_back(metrics_json(model->config().name, model->members(), model->config().network.modes, m));
        log << "experiments: Table 1 · " << q.suite << " · " << model->config().name << " done\n";
      }
      fs::create_directories(cache_dir);
      write_file_atomically(cache, nlohmann::json{{"suite", q.suite}, {"files", files.size()}, {"rows", rows}}.dump(2) + "\n");
    }
    md << "| model | M | K | n | ADE | FDE | NLL | wADE | wFDE | wNLL | minADE | minFDE | minNLL | in 1σ | in 2σ | H(w) |\n";
    md << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : rows) {
      md << "| " << r["name"].get<std::string>() << " | " << r["members"].get<int>() << " | " << r["modes"].get<int>() << " | "
         << r["samples"].get<std::size_t>();
      csv << t.name << ',' << q.suite << ',' << r["name"].get<std::string>() << ',' << r["members"].get<int>() << ','
          << r["modes"].get<int>() << ',' << r["samples"].get<std::size_t>();
      const bool none = r["samples"].get<std::size_t>() == 0;  // e.g. no scenario with dt = 0.1 s and a full future
      for (const auto& k : kTable1Metrics) {
        md << " | " << (none ? "–" : fmt(r[k].get<double>(), "%.3f"));
        csv << ',' << (none ? "" : fmt(r[k].get<double>(), "%.4f"));
      }
      for (const char* k : {"inside_1sigma", "inside_2sigma", "mode_entropy"}) {
        md << " | " << (none ? "–" : fmt(r[k].get<double>(), "%.3f"));
        csv << ',' << (none ? "" : fmt(r[k].get<double>(), "%.4f"));
      }
      md << " |\n";
      csv << '\n';
    }
    if (si == 0) {
      for (const auto& [name, vals] : t.paper) {
        md << "| paper: " << name << " | | | ";
        for (const auto& k : kTable1Metrics) {
          std::string v = "–";
          for (const auto& [key, x] : vals) {
            if (key == k) v = fmt(x, "%.3f");
          }
          md << " | " << v;
        }
        md << " | | | |\n";
      }
    }
    md << "\n";
  }
  save_table(o, t.name, md.str(), csv.str(), report);
}

// One case figure: find its scenario (named, or selected from finished cells) and run uap compare's case.
void run_plan_case(const ExperimentPlan& plan, const ExperimentCase& c, const ExperimentOptions& o,
                   const std::map<std::string, std::vector<fs::path>>& scenarios, const std::map<std::string, bool>& present,
                   std::ostream& log, ExperimentReport& report) {
  const fs::path dir = o.out / (o.quick ? "cases-quick" : "cases") / c.name;
  if (fs::exists(dir / "case.json")) {
    report.cases.push_back(dir);
    return;
  }
  const auto here = present.find(c.suite);
  if (here == present.end() || !here->second || o.tables_only) return;
  const std::vector<fs::path>& files = scenarios.at(c.suite);
  fs::path chosen;
  std::string why;
  if (!c.scenario.empty()) {
    for (const auto& f : files) {
      if (f.stem() == c.scenario) chosen = f;
    }
    if (chosen.empty() && o.quick && !files.empty()) {
      chosen = files.front();
      why = "quick run: a stand-in for " + c.scenario;
    }
    if (chosen.empty()) {
      throw std::runtime_error(plan.file.string() + ": cases." + c.name + ": scenario " + c.scenario + " is not in suite " + c.suite);
    }
    if (why.empty()) why = "named in the plan";
  } else {
    std::map<std::string, std::map<std::string, std::string>> outcome;  // method -> scenario id -> outcome
    std::vector<std::string> needed = c.fails;
    needed.push_back(c.succeeds);
    for (const auto& m : needed) {
      const fs::path results = ExperimentCell{c.suite, m, "sampling", c.perception}.dir(o.out, o.quick) / "results.csv";
      if (!fs::exists(results)) {
        log << "experiments: case " << c.name << " waits for the cell " << c.suite << " · " << m << " · sampling · "
            << c.perception << "\n";
        return;
      }
      for (const auto& r : read_results_csv(results)) outcome[m][r.scenario] = r.outcome;
    }
    for (const auto& f : files) {
      const std::string id = f.stem().string();
      if (outcome[c.succeeds][id] != "success") continue;
      bool all_fail = true;
      for (const auto& m : c.fails) all_fail = all_fail && outcome[m][id] != "success";
      if (all_fail) {
        chosen = f;
        break;
      }
    }
    if (chosen.empty()) {
      fs::create_directories(dir);
      std::string list;
      for (const auto& m : c.fails) list += (list.empty() ? "" : ", ") + m;
      const std::string text = "### " + c.title + "\n\nNo scenario of suite " + c.suite + " where " + c.succeeds +
                               " reaches the goal and none of " + list + " does (sampling planner, perception " +
                               c.perception + ").\n";
      write_file_atomically(dir / "case.md", text);
      write_file_atomically(dir / "case.json", nlohmann::json{{"scenario", nullptr}, {"title", c.title}, {"reason", text}}.dump(2) + "\n");
      log << "experiments: case " << c.name << ": no scenario qualifies\n";
      report.cases.push_back(dir);
      return;
    }
    why = "the first where " + c.succeeds + " alone succeeds";
  }
  log << "experiments: case " << c.name << ": " << chosen.filename().string() << " (" << why << ")\n";
  CaseRequest q;
  q.scenario = chosen;
  q.methods_file = plan.methods_file;
  q.out = dir;
  q.perception = c.perception;
  q.title = c.title + " — " + chosen.stem().string() + (c.perception == "ideal" ? "" : " · " + c.perception) +
            (o.quick ? " (quick run)" : "");
  for (const auto& m : c.methods) q.runs.push_back({m, m, c.planner});
  (void)run_case(q);
  report.cases.push_back(dir);
}

// tables/timing.md and .csv: the wall time each finished cell recorded (timing.json), their sum,
// and how many cells have no record (finished before cells recorded it) or are not run yet.
void write_timing_table(const std::vector<ExperimentCell>& cells, const ExperimentOptions& o,
                        const std::map<std::string, bool>& present, ExperimentReport& report) {
  std::ostringstream md, csv;
  md << "### Cell wall times\n\nEach finished cell's wall time (evaluation and writing, with the worker processes it "
        "ran with), from its folder's timing.json.\n\n| suite | method | planner | perception | scenarios | jobs | "
        "wall (s) |\n|---|---|---|---|---|---|---|\n";
  csv << "suite,method,planner,perception,scenarios,jobs,wall_s\n";
  double total = 0.0;
  int recorded = 0, unrecorded = 0, not_run = 0;
  for (const ExperimentCell& c : cells) {
    const fs::path dir = c.dir(o.out, o.quick);
    std::string scen = "–", jobs = "–", wall, wall_csv;
    if (!present.count(c.suite) || !present.at(c.suite)) {
      wall = "suite absent";
    } else if (!fs::exists(dir / "results.csv")) {
      wall = "not run yet";
      ++not_run;
    } else if (std::ifstream in(dir / "timing.json"); in) {
      nlohmann::json j;
      try {
        in >> j;
        const double w = j.at("wall_s").get<double>();
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.1f", w);
        wall = wall_csv = buf;
        scen = std::to_string(j.at("scenarios").get<long>());
        jobs = std::to_string(j.at("jobs").get<int>());
        total += w;
        ++recorded;
      } catch (const std::exception& e) {
        throw std::runtime_error((dir / "timing.json").string() + ": " + e.what());
      }
    } else {
      wall = "not recorded";
      ++unrecorded;
    }
    md << "| " << c.suite << " | " << c.method << " | " << c.planner << " | " << c.perception << " | " << scen << " | "
       << jobs << " | " << wall << " |\n";
    csv << c.suite << ',' << c.method << ',' << c.planner << ',' << c.perception << ',' << (wall_csv.empty() ? "" : scen)
        << ',' << (wall_csv.empty() ? "" : jobs) << ',' << wall_csv << '\n';
  }
  char buf[160];
  std::snprintf(buf, sizeof buf, "\nRecorded: %d of %zu cells, %.0f s (%.2f h) in all; not recorded: %d; not run yet: %d.\n",
                recorded, cells.size(), total, total / 3600.0, unrecorded, not_run);
  md << buf;
  save_table(o, "timing", md.str(), csv.str(), report);
}

}  // namespace

std::vector<std::vector<std::size_t>> experiment_groups(const ExperimentPlan& plan, const std::vector<ExperimentCell>& cells) {
  const MethodRegistry registry =
      MethodRegistry::load(plan.methods_file.empty() ? MethodRegistry::default_file() : plan.methods_file);
  std::vector<std::vector<std::size_t>> groups;
  std::map<std::string, std::size_t> open;  // group key -> index of its newest group
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const ExperimentCell& c = cells[i];
    const std::string identity = predictor_identity(registry.spec(c.method));
    if (identity.empty()) {
      groups.push_back({i});
      continue;
    }
    const std::string key = c.suite + '\n' + c.perception + '\n' + identity;
    const auto it = open.find(key);
    if (it != open.end() && groups[it->second].size() < kMaxExperimentGroup) {
      groups[it->second].push_back(i);
    } else {
      open[key] = groups.size();
      groups.push_back({i});
    }
  }
  return groups;
}

ExperimentReport run_experiments(const ExperimentPlan& plan, const ExperimentOptions& o, std::ostream& log) {
  if (o.shard_count < 1 || o.shard_index < 1 || o.shard_index > o.shard_count) {
    throw std::invalid_argument("experiments: shard " + std::to_string(o.shard_index) + "/" +
                                std::to_string(o.shard_count) + " is not i/n with 1 <= i <= n");
  }
  ExperimentReport report;
  std::map<std::string, std::vector<fs::path>> scenarios;
  std::map<std::string, bool> present;
  std::set<std::string> used;
  for (const auto& t : plan.tables) {
    if (o.quick && !t.in_quick) continue;
    for (const auto& s : t.suites) used.insert(s);
  }
  if (o.shard_index == 1) {
    if (plan.prediction) {
      for (const auto& q : plan.prediction->suites) used.insert(q.suite);
    }
    for (const auto& c : plan.cases) used.insert(c.suite);
  }
  for (const auto& s : plan.suites) {
    if (!used.count(s.name)) continue;
    bool here = true;
    scenarios[s.name] = suite_scenarios(s, o, log, here);
    present[s.name] = here;
    if (!here) log << "experiments: suite " << s.name << " skipped (" << s.scenarios.string() << " not present)\n";
  }
  ExperimentPlan active = plan;
  active.tables.clear();
  for (const auto& t : plan.tables) {
    if (!o.quick || t.in_quick) active.tables.push_back(t);
  }
  const std::vector<ExperimentCell> cells = experiment_cells(active);
  report.cells_total = static_cast<int>(cells.size());
  const std::vector<std::vector<std::size_t>> groups = experiment_groups(active, cells);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::vector<std::size_t> todo;
    for (const std::size_t i : groups[g]) {
      if (fs::exists(cells[i].dir(o.out, o.quick) / "results.csv")) {
        ++report.cells_reused;
      } else if (o.tables_only || static_cast<int>(g % static_cast<std::size_t>(o.shard_count)) != o.shard_index - 1 ||
                 !present[cells[i].suite]) {
        ++report.cells_missing;
      } else {
        todo.push_back(i);
      }
    }
    if (todo.empty()) continue;
    const ExperimentCell& first = cells[todo.front()];
    log << "experiments: group " << (g + 1) << "/" << groups.size() << ": " << first.suite << " · " << first.perception
        << " (" << scenarios[first.suite].size() << " scenarios), cells";
    for (const std::size_t i : todo) log << ' ' << (i + 1) << " (" << cells[i].method << " · " << cells[i].planner << ")";
    log << " of " << cells.size() << "\n";
    EvaluationRequest req;
    req.scenarios = scenarios[first.suite];
    for (const std::size_t i : todo) req.runs.push_back({cells[i].method, cells[i].planner});
    req.perception = first.perception;
    req.jobs = o.jobs;
    req.methods_file = plan.methods_file;
    req.progress = o.progress;
    const auto t_group = std::chrono::steady_clock::now();
    EvaluationOutput out = evaluate(req, log);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_group).count();
    // The group's wall time apportioned to its cells by their summed planning cycles (which charge
    // a shared prediction to every cell that uses it), so the cells' times add up to the group's.
    std::vector<double> cycle_s(todo.size(), 0.0);
    for (const auto& r : out.results) {
      for (std::size_t k = 0; k < todo.size(); ++k) {
        if (r.method == cells[todo[k]].method && r.planner == cells[todo[k]].planner) {
          cycle_s[k] += r.plan_ms_mean * r.steps / 1000.0;
        }
      }
    }
    double cycle_total = 0.0;
    for (const double c : cycle_s) cycle_total += c;
    for (std::size_t k = 0; k < todo.size(); ++k) {
      const ExperimentCell& c = cells[todo[k]];
      std::vector<ScenarioResult> results;
      for (const auto& r : out.results) {
        if (r.method == c.method && r.planner == c.planner) results.push_back(r);
      }
      std::vector<StepTime> steps;
      for (const auto& st : out.steps) {
        if (st.method == c.method && st.planner == c.planner) steps.push_back(st);
      }
      const double share = cycle_total > 0.0 ? cycle_s[k] / cycle_total : 1.0 / static_cast<double>(todo.size());
      nlohmann::json timing{{"wall_s", wall_s * share}, {"jobs", o.jobs}, {"scenarios", req.scenarios.size()}};
      if (todo.size() > 1) {
        nlohmann::json with = nlohmann::json::array();
        for (const std::size_t i : todo) {
          if (i != todo[k]) with.push_back(cells[i].method + " · " + cells[i].planner);
        }
        timing["group_wall_s"] = wall_s;
        timing["shared_with"] = with;
      }
      // results.csv last: its presence marks the cell finished (write_result_dir writes it first, so
      // the cell is written into a temporary folder and renamed)
      const fs::path dir = c.dir(o.out, o.quick);
      const fs::path tmp = dir.parent_path() / (dir.filename().string() + ".partial");
      fs::remove_all(tmp);
      (void)write_result_dir(tmp, std::move(results), std::move(steps));
      write_file_atomically(tmp / "timing.json", timing.dump(2) + "\n");
      fs::remove_all(dir);
      fs::rename(tmp, dir);
      ++report.cells_run;
    }
    log << "experiments: group " << (g + 1) << "/" << groups.size() << " finished in " << std::lround(wall_s) << " s ("
        << todo.size() << " cells)\n";
  }
  for (const auto& t : active.tables) write_table(active, t, o, present, report);
  write_timing_table(cells, o, present, report);
  if (o.shard_index == 1) {
    if (plan.prediction) write_prediction_table(*plan.prediction, o, scenarios, present, log, report);
    for (const auto& c : plan.cases) run_plan_case(plan, c, o, scenarios, present, log, report);
  }
  return report;
}

}  // namespace uap::sim
