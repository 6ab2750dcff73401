// The experiment runner: each suite's scenarios (folders, generated splits), the cells in groups
// (resumable, sharded, with shared predictions), the case figures, then every table.
#include "uap_experiments/experiments.hpp"

#include "experiments_internal.hpp"
#include "uap_experiments/cases.hpp"
#include "uap_experiments/evaluation.hpp"
#include "uap_generator/generator.hpp"
#include "uap_sim/config_paths.hpp"
#include "uap_sim/methods.hpp"
#include "uap_sim/perception.hpp"
#include "uap_sim/prediction_memo.hpp"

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

using namespace detail;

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
      generator::DatasetRequest req;
      req.out = source;
      req.count = count;
      req.seed = s.seed;
      req.jobs = std::max(1, o.jobs);
      (void)generator::generate_dataset(req, o.progress ? &log : nullptr);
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
    try {
      files = split_scenarios(source, s.split);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error("suite " + s.name + ": " + e.what());
    }
  } else {
    files = list_scenarios(source);
  }
  if (s.every > 1) {
    std::vector<fs::path> picked;
    for (std::size_t i = 0; i < files.size(); i += static_cast<std::size_t>(s.every)) picked.push_back(files[i]);
    files = std::move(picked);
  }
  return o.quick ? spread(files, s.quick_count) : files;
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


}  // namespace

std::vector<std::vector<std::size_t>> experiment_groups(const ExperimentPlan& plan, const std::vector<ExperimentCell>& cells) {
  const sim::MethodRegistry registry =
      sim::MethodRegistry::load(plan.methods_file.empty() ? sim::MethodRegistry::default_file() : plan.methods_file);
  std::vector<std::vector<std::size_t>> groups;
  std::map<std::string, std::size_t> open;  // group key -> index of its newest group
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const ExperimentCell& c = cells[i];
    const std::string identity = sim::predictor_identity(registry.spec(c.method));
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

namespace {

/// What a killed run can leave in DIR: cell folders in the making (`*.partial`) and the temporary
/// files of atomic writes (`.NAME.tmp-XXXXXX`). Removed before an unsharded run (shards may share
/// DIR while running, so a shard leaves them to the run that owns them).
void remove_leftovers(const fs::path& out, std::ostream& log) {
  if (!fs::exists(out)) return;
  std::vector<fs::path> stale;
  for (auto it = fs::recursive_directory_iterator(out); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    const bool partial = it->is_directory() && name.size() > 8 && name.ends_with(".partial");
    const bool temporary = it->is_regular_file() && name.starts_with(".") && name.find(".tmp-") != std::string::npos;
    if (partial || temporary) {
      stale.push_back(it->path());
      if (partial) it.disable_recursion_pending();
    }
  }
  for (const fs::path& p : stale) {
    log << "experiments: removing " << p.string() << " (left by an interrupted run)\n";
    fs::remove_all(p);
  }
}

}  // namespace

ExperimentReport run_experiments(const ExperimentPlan& plan, const ExperimentOptions& o, std::ostream& log) {
  if (o.shard_count < 1 || o.shard_index < 1 || o.shard_index > o.shard_count) {
    throw std::invalid_argument("experiments: shard " + std::to_string(o.shard_index) + "/" +
                                std::to_string(o.shard_count) + " is not i/n with 1 <= i <= n");
  }
  if (o.shard_count == 1 && !o.tables_only) remove_leftovers(o.out, log);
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
  for (const auto& name : o.suites) {
    if (std::none_of(plan.suites.begin(), plan.suites.end(), [&](const ExperimentSuite& s) { return s.name == name; })) {
      throw std::invalid_argument("experiments: --suites names '" + name + "', which the plan does not have");
    }
  }
  for (const auto& s : plan.suites) {
    if (!used.count(s.name)) continue;
    if (!o.suites.empty() && std::find(o.suites.begin(), o.suites.end(), s.name) == o.suites.end()) {
      present[s.name] = false;
      log << "experiments: suite " << s.name << " not selected (--suites)\n";
      continue;
    }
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
    if (!plan.lattice.empty()) req.method_params["lattice"] = plan.lattice;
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


}  // namespace uap::experiments
