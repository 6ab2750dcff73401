// The experiment plan's tables: bootstrap intervals of each cell's SR / CR / AS, Tables 2-7 beside
// the paper's figures, Table 1 (prediction metrics per suite) and the cells' wall times, each as
// Markdown + CSV.
#include "uap_experiments/experiments.hpp"

#include "experiments_internal.hpp"
#include "uap_experiments/evaluation.hpp"
#include "uap_prediction/constant_velocity.hpp"
#include "uap_prediction/metrics.hpp"
#include "uap_prediction/network_predictor.hpp"
#include "uap_scenario/io.hpp"

#include <nlohmann/json.hpp>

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

namespace uap::experiments {

namespace detail {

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

// The paired tests of one (suite, perception) block: every row against the table's first row with
// the same planner, and with two or more planners every row's other planners against its first.
void write_paired_tests(const ExperimentTable& t, const std::string& suite, const std::string& perception,
                        const std::map<std::pair<std::size_t, std::string>, std::vector<ScenarioResult>>& ran,
                        std::ostream& md, std::ostream& csv) {
  struct Pair {
    std::size_t row, against_row;
    std::string planner, against_planner;
  };
  std::vector<Pair> pairs;
  for (const auto& planner : t.planners) {
    for (std::size_t ri = 1; ri < t.rows.size(); ++ri) pairs.push_back({ri, 0, planner, planner});
  }
  for (std::size_t pi = 1; pi < t.planners.size(); ++pi) {
    for (std::size_t ri = 0; ri < t.rows.size(); ++ri) pairs.push_back({ri, ri, t.planners[pi], t.planners[0]});
  }
  bool header = false;
  for (const Pair& q : pairs) {
    const auto a = ran.find({q.row, q.planner});
    const auto b = ran.find({q.against_row, q.against_planner});
    if (a == ran.end() || b == ran.end()) continue;
    if (!header) {
      md << kPairedTestsNote << "\n\n";
      md << "| row | planner | against | pairs | only row | only against | p |\n|---|---|---|---|---|---|---|\n";
      header = true;
    }
    const PairedSuccess s = paired_success(a->second, b->second);
    const std::string against = t.rows[q.against_row].label + (q.planner == q.against_planner ? "" : " (" + q.against_planner + ")");
    md << "| " << t.rows[q.row].label << " | " << q.planner << " | " << against << " | " << s.pairs << " | " << s.only_a
       << " | " << s.only_b << " | " << fmt(s.p, "%.3f") << (s.p < 0.05 ? " *" : "") << " |\n";
    csv << t.name << ',' << suite << ',' << perception << ",\"" << t.rows[q.row].label << "\"," << q.planner << ",\""
        << t.rows[q.against_row].label << "\"," << q.against_planner << ',' << s.pairs << ',' << s.only_a << ','
        << s.only_b << ',' << fmt(s.p, "%.4f") << '\n';
  }
  if (header) md << "\n";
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
  std::ostringstream paired_csv;
  paired_csv << "table,suite,perception,row,planner,against_row,against_planner,pairs,only_row,only_against,p\n";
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
      std::map<std::pair<std::size_t, std::string>, std::vector<ScenarioResult>> ran;  // (row, planner)
      for (std::size_t ri = 0; ri < t.rows.size(); ++ri) {
        const auto& row = t.rows[ri];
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
          std::vector<ScenarioResult>& rs = ran[{ri, planner}] = read_results_csv(results);
          const CellFigures f = cell_figures(rs, plan.bootstrap_samples, plan.bootstrap_seed);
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
      write_paired_tests(t, suite, perception, ran, md, paired_csv);
    }
  }
  save_table(o, t.name, md.str(), csv.str(), report);
  const fs::path paired = o.out / (o.quick ? "tables-quick" : "tables") / (t.name + "_paired.csv");
  write_file_atomically(paired, paired_csv.str());
  report.tables.push_back(paired);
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
        rows.push_back(metrics_json(model->config().name, model->members(), model->config().network.predicted_modes(), m));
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


}  // namespace detail

}  // namespace uap::experiments
