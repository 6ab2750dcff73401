// The experiment plan: loading and checking paper.yaml, the cell list, resumable / sharded runs,
// bootstrap intervals and the per-table Markdown + CSV files.
#include "uap_sim/experiments.hpp"

#include "uap_sim/config_paths.hpp"
#include "uap_sim/evaluation.hpp"
#include "uap_sim/generator.hpp"
#include "uap_sim/methods.hpp"
#include "uap_sim/perception.hpp"

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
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
  const fs::path dir = o.out / (o.quick ? "tables-quick" : "tables");
  fs::create_directories(dir);
  write_file_atomically(dir / (t.name + ".md"), md.str());
  write_file_atomically(dir / (t.name + ".csv"), csv.str());
  report.tables.push_back(dir / (t.name + ".md"));
  report.tables.push_back(dir / (t.name + ".csv"));
}

}  // namespace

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
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const ExperimentCell& c = cells[i];
    const fs::path dir = c.dir(o.out, o.quick);
    if (fs::exists(dir / "results.csv")) {
      ++report.cells_reused;
      continue;
    }
    if (static_cast<int>(i % static_cast<std::size_t>(o.shard_count)) != o.shard_index - 1 || !present[c.suite]) {
      ++report.cells_missing;
      continue;
    }
    log << "experiments: cell " << (i + 1) << "/" << cells.size() << ": " << c.suite << " · " << c.method << " · "
        << c.planner << " · " << c.perception << " (" << scenarios[c.suite].size() << " scenarios)\n";
    EvaluationRequest req;
    req.scenarios = scenarios[c.suite];
    req.methods = {c.method};
    req.planner = c.planner;
    req.perception = c.perception;
    req.jobs = o.jobs;
    req.methods_file = plan.methods_file;
    req.progress = o.progress;
    EvaluationOutput out = evaluate(req, log);
    // results.csv last: its presence marks the cell finished (write_result_dir writes it first, so
    // the cell is written into a temporary folder and renamed)
    const fs::path tmp = dir.parent_path() / (dir.filename().string() + ".partial");
    fs::remove_all(tmp);
    (void)write_result_dir(tmp, std::move(out.results), std::move(out.steps));
    fs::remove_all(dir);
    fs::rename(tmp, dir);
    ++report.cells_run;
  }
  for (const auto& t : active.tables) write_table(active, t, o, present, report);
  return report;
}

}  // namespace uap::sim
