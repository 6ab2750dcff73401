// Case studies: several methods on one scenario, pictures and a table.
#include "uap_experiments/cases.hpp"

#include "uap_scenario/io.hpp"
#include "uap_experiments/evaluation.hpp"
#include "uap_viz/run_render.hpp"
#include "uap_experiments/run_log.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace uap::experiments {

namespace fs = std::filesystem;

namespace {

std::string num(double v, const char* f = "%.3f") {
  if (v < 0) return "–";
  char buf[32];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

CaseReport run_case(const CaseRequest& q) {
  if (q.runs.empty()) throw std::runtime_error("case: no method to run");
  if (!fs::exists(q.scenario)) throw std::runtime_error(q.scenario.string() + ": no such file");
  const auto registry = sim::MethodRegistry::load(q.methods_file.empty() ? sim::MethodRegistry::default_file() : q.methods_file);
  const sim::PerceptionConfig perception = sim::perception_preset(q.perception);
  std::vector<sim::MethodSpec> specs;
  for (const CaseRun& r : q.runs) specs.push_back(registry.spec(r.method));  // throws naming an unknown one
  const scenario::Scenario sc = scenario::read_scenario(q.scenario);
  CaseReport report;
  std::vector<viz::ComparedRun> drawn;
  for (std::size_t i = 0; i < q.runs.size(); ++i) {
    sim::SimulationResult full;
    const ScenarioResult r = evaluate_one(q.scenario, specs[i], q.runs[i].planner, perception, nullptr, &full);
    if (r.outcome == "error" || r.outcome == "skipped") {
      // Errors from the method registry already begin "method NAME: "; say it once.
      const std::string prefix = "method " + q.runs[i].method + ": ";
      throw std::runtime_error(q.scenario.string() + ": " + (r.error.rfind(prefix, 0) == 0 ? "" : prefix) + r.error);
    }
    CaseRow row;
    row.label = q.runs[i].label;
    row.result = r;
    double sum = 0.0;
    int n = 0;
    for (const sim::StepRecord& s : full.steps) {
      if (s.risk_ground_truth >= 0) {
        row.max_risk_ground_truth = std::max(row.max_risk_ground_truth, s.risk_ground_truth);
        sum += s.risk_ground_truth;
        ++n;
      }
      if (s.risk_prediction >= 0) row.max_risk_prediction = std::max(row.max_risk_prediction, s.risk_prediction);
    }
    if (n > 0) row.mean_risk_ground_truth = sum / n;
    report.rows.push_back(row);
    drawn.push_back({q.runs[i].label, std::move(full)});
  }
  const std::string title = q.title.empty() ? sc.benchmark_id + " · " + q.perception : q.title;
  fs::create_directories(q.out);
  report.files = viz::render_comparison(sc, drawn, q.out / "timeseries.png", q.out / "scene.png", title);
  nlohmann::json j{{"scenario", q.scenario.string()}, {"title", title}, {"perception", q.perception}, {"runs", nlohmann::json::array()}};
  for (const CaseRow& r : report.rows) {
    nlohmann::json o = outcome_json(q.scenario.string(), r.result);
    o["label"] = r.label;
    o["max_risk_ground_truth"] = r.max_risk_ground_truth;
    o["mean_risk_ground_truth"] = r.mean_risk_ground_truth;
    o["max_risk_prediction"] = r.max_risk_prediction;
    j["runs"].push_back(o);
  }
  // case.json last: its presence marks the case finished (uap experiments resumes on it)
  write_file_atomically(q.out / "case.md", case_markdown(report, title));
  write_file_atomically(q.out / "case.json", j.dump(2) + "\n");
  report.files.push_back(q.out / "case.md");
  report.files.push_back(q.out / "case.json");
  return report;
}

std::string case_markdown(const CaseReport& report, const std::string& title) {
  std::ostringstream md;
  md << "### " << title << "\n\n";
  md << "| run | outcome | step | time to goal [s] | mean speed [m/s] | max risk (GT) | mean risk (GT) | max risk (pred.) | plan ms |\n";
  md << "|---|---|---|---|---|---|---|---|---|\n";
  for (const CaseRow& r : report.rows) {
    md << "| " << r.label << " | " << r.result.outcome << " | " << r.result.outcome_step << " | "
       << num(r.result.time_to_goal_s, "%.1f") << " | " << num(r.result.mean_speed_mps, "%.2f") << " | "
       << num(r.max_risk_ground_truth, "%.4g") << " | " << num(r.mean_risk_ground_truth, "%.4g") << " | "
       << num(r.max_risk_prediction, "%.4g") << " | " << num(r.result.plan_ms_mean, "%.1f") << " |\n";
  }
  md << "\nGT = against the obstacles' recorded futures; pred. = against the method's own prediction.\n";
  return md.str();
}

}  // namespace uap::experiments
