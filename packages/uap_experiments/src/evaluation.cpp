// Evaluation harness: scenario lists, shards, worker processes (fork), progress bar with ETA.
#include "uap_experiments/evaluation.hpp"

#include "uap_core/parallel.hpp"

#include "uap_scenario/io.hpp"
#include "uap_sim/oracle.hpp"
#include "uap_generator/solution.hpp"

#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>

namespace uap::experiments {

namespace fs = std::filesystem;

std::vector<fs::path> split_scenarios(const fs::path& folder, const std::string& split) {
  const fs::path file = folder / "split.json";
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string() + " (not a dataset folder written by uap generate?)");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
  if (!j.is_object() || !j.contains(split) || !j[split].is_array()) {
    throw std::runtime_error(file.string() + ": no list '" + split + "' (train, validation or test)");
  }
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& f : j[split]) {
    if (!f.is_string()) throw std::runtime_error(file.string() + ": '" + split + "' holds a non-string entry");
    files.push_back(folder / f.get<std::string>());
    if (!fs::exists(files.back(), ec)) {
      throw std::runtime_error(file.string() + ": '" + split + "' lists " + f.get<std::string>() + ", which does not exist");
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<fs::path> list_scenarios(const fs::path& dir_or_list) {
  std::error_code ec;
  std::vector<fs::path> out;
  if (fs::is_directory(dir_or_list, ec)) {
    for (const auto& e : fs::directory_iterator(dir_or_list)) {
      if (!e.is_regular_file() || e.path().extension() != ".xml" || generator::is_solution_file(e.path())) continue;
      out.push_back(e.path());
    }
    std::sort(out.begin(), out.end());
    if (out.empty()) throw std::runtime_error(dir_or_list.string() + ": no scenario (*.xml) in the folder");
    return out;
  }
  std::ifstream in(dir_or_list);
  if (!in) throw std::runtime_error(dir_or_list.string() + ": neither a folder nor a readable list file");
  // One scenario file (*.xml, or any file that starts as XML does) is a suite of its own: read as a
  // list, its first line would be taken for a path.
  in >> std::ws;
  if (dir_or_list.extension() == ".xml" || in.peek() == '<') return {dir_or_list};
  in.clear();
  in.seekg(0);
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    line.erase(0, line.find_first_not_of(" \t\r"));
    line.erase(line.find_last_not_of(" \t\r") + 1);
    if (line.empty()) continue;
    fs::path p(line);
    if (p.is_relative()) p = dir_or_list.parent_path() / p;
    if (!fs::exists(p, ec)) {
      throw std::runtime_error(dir_or_list.string() + ": line " + std::to_string(line_no) + ": " + p.string() +
                               " does not exist");
    }
    out.push_back(p);
  }
  if (out.empty()) throw std::runtime_error(dir_or_list.string() + ": the list names no scenario");
  return out;
}

void parse_shard(const std::string& text, int& i, int& n) {
  const auto slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    std::size_t a = 0, b = 0;
    i = std::stoi(text.substr(0, slash), &a);
    n = std::stoi(text.substr(slash + 1), &b);
    if (a != slash || b != text.size() - slash - 1) throw std::invalid_argument("trailing text");
  } catch (const std::exception&) {
    throw std::invalid_argument("--shard '" + text + "': expected i/n, e.g. 2/4");
  }
  if (n < 1 || i < 1 || i > n) throw std::invalid_argument("--shard '" + text + "': need 1 <= i <= n");
}

std::vector<fs::path> shard(const std::vector<fs::path>& all, int i, int n) {
  if (n < 1 || i < 1 || i > n) throw std::invalid_argument("shard " + std::to_string(i) + "/" + std::to_string(n) + ": need 1 <= i <= n");
  std::vector<fs::path> out;
  for (std::size_t k = static_cast<std::size_t>(i - 1); k < all.size(); k += static_cast<std::size_t>(n)) out.push_back(all[k]);
  return out;
}

std::uint64_t scenario_seed(std::uint64_t base, const std::string& id) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a
  for (const unsigned char c : id) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  std::uint64_t z = base + 0x9E3779B97F4A7C15ULL * (h | 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

namespace {
/// Mean |jerk| (from the driven speeds) and mean |steering rate| (from the driven curvatures, as
/// atan(L kappa)) of a run.
void comfort(const core::Trajectory& driven, double wheelbase_m, double dt, double& jerk, double& steer_rate) {
  const auto& st = driven.states;
  jerk = steer_rate = 0.0;
  double js = 0.0, ss = 0.0;
  int jn = 0, sn = 0;
  for (std::size_t k = 2; k < st.size(); ++k) {
    const double a1 = (st[k].v - st[k - 1].v) / dt, a0 = (st[k - 1].v - st[k - 2].v) / dt;
    js += std::abs(a1 - a0) / dt;
    ++jn;
  }
  for (std::size_t k = 1; k < st.size(); ++k) {
    ss += std::abs(std::atan(wheelbase_m * st[k].curvature) - std::atan(wheelbase_m * st[k - 1].curvature)) / dt;
    ++sn;
  }
  if (jn > 0) jerk = js / jn;
  if (sn > 0) steer_rate = ss / sn;
}

/// A scenario the method cannot run by construction (reported, not an error).
struct Skipped : std::runtime_error {
  using std::runtime_error::runtime_error;
};
}  // namespace

namespace {

/// One planning problem of a read scenario.
ScenarioResult run_problem(const scenario::Scenario& sc, const fs::path& file, const scenario::PlanningProblem& pp,
                           const sim::MethodSpec& method, const std::string& planner, const sim::PerceptionConfig& perception,
                           std::vector<StepTime>* steps, sim::SimulationResult* full, const sim::StepObserver& observer,
                           int record_plans_every, sim::PredictionMemo* memo, const fs::path& solutions_dir) {
  ScenarioResult r;
  r.file = file.filename().string();
  r.scenario = sc.benchmark_id;
  r.method = method.name;
  r.planner = (!planner.empty() && !method.planner_fixed) ? planner : method.planner;
  r.perception = perception.name;
  r.planning_problem = pp.id;
  try {
    sim::MethodContext ctx{&sc, file, pp.id};
    sim::MethodInstance inst = sim::instantiate(method, ctx, planner);
    if (memo != nullptr && inst.predictor != nullptr) {
      inst.predictor = std::make_unique<sim::MemoizedPredictor>(std::move(inst.predictor), sim::predictor_identity(method), *memo);
    }
    sim::SimulationConfig config;
    config.record_plans_every = record_plans_every;
    config.risk_curves = full != nullptr || static_cast<bool>(observer);  // nothing else reads them
    sim::ClosedLoop loop(sc, pp.id, config);
    for (const std::string& n : loop.notes()) r.note += (r.note.empty() ? "" : "; ") + n;
    // A start no planner can change: the scenario is not a planning task for this product.
    const core::State ego0 = sim::initial_ego_state(sc, pp);
    const sim::ClosedLoop::Check start = loop.check(ego0, loop.first_step());
    if (start.collision) {
      throw Skipped(file.string() + ": the initial state already overlaps obstacle " + std::to_string(start.obstacle_id));
    }
    if (start.off_road) {
      if (!loop.start_overhang_tolerated(ego0)) {
        throw Skipped(file.string() + ": the initial footprint already leaves the drivable area (more than the rear "
                      "overhang or " + std::to_string(static_cast<int>(sim::ClosedLoop::kStartTolerance_m * 100)) + " cm)");
      }
      r.note += std::string(r.note.empty() ? "" : "; ") + "start accepted with the rear overhang off the map";
    }
    if (!loop.setup_error().empty() && r.planner != "solution_replay") {
      throw Skipped(file.string() + ": planning problem " + std::to_string(pp.id) + ": " + loop.setup_error());
    }
    sim::PerceptionConfig pc = perception;
    pc.seed = scenario_seed(perception.seed, sc.benchmark_id);
    const sim::OraclePredictor truth(sc, sim::OraclePredictor::default_covariance());
    sim::GroundTruthRisk gt;
    gt.model = inst.ground_truth_risk.get();
    gt.futures = [&truth](double t0, int n, double dt) { return truth.predict_all(t0, n, dt); };
    sim::SimulationResult sim = loop.run(*inst.planner, inst.predictor.get(), inst.risk.get(), pc, observer,
                                    inst.risk != nullptr ? &gt : nullptr);
    r.outcome = std::string(to_string(sim.outcome));
    r.outcome_step = sim.outcome_step;
    r.collision_obstacle = sim.collision_obstacle;
    r.time_to_goal_s = sim.time_to_goal_s;
    r.mean_speed_mps = sim.mean_speed_mps;
    r.steps = sim.planned_steps;
    r.plan_ms_mean = sim.plan_ms_mean;
    r.plan_ms_max = sim.plan_ms_max;
    r.failure_cause = sim.failure_cause;
    if (sim.outcome != sim::Outcome::success) {
      r.goal_distance_m = std::isfinite(sim.approach.distance_m) ? sim.approach.distance_m : -1.0;
      r.goal_failed = sim.approach.failed;
    }
    comfort(sim.driven, config.vehicle.wheelbase_m(), sc.dt, r.mean_abs_jerk_mps3, r.mean_abs_steering_rate_radps);
    std::map<std::string, int> reasons;
    for (const auto& st : sim.steps) {
      if (st.status != core::PlanStatus::fallback) continue;
      ++r.fallback_steps;
      ++reasons[st.reason.empty() ? "unspecified" : st.reason];
    }
    r.fallback_reasons = encode_counts(reasons);
    if (steps != nullptr) {
      for (const auto& s : sim.steps) {
        if (s.step == sim.outcome_step) continue;  // the terminal step is not planned
        steps->push_back({r.scenario, r.method, r.planner, r.perception, s.step, s.plan_ms});
      }
    }
    if (!solutions_dir.empty()) {
      generator::Solution sol;
      sol.benchmark_id = sc.benchmark_id;
      sol.planning_problem_id = pp.id;
      sol.dt_s = sc.dt;
      sol.trajectory = sim.driven;
      sol.first_step = loop.first_step();
      sol.processor = "uap " + r.method + " (" + r.planner + " planner, " + r.perception + " perception)";
      sol.computation_time_s = 1e-3 * sim.plan_ms_mean * sim.planned_steps;
      fs::create_directories(solutions_dir);
      generator::write_solution(sol, solutions_dir / (sc.benchmark_id + "_" + std::to_string(pp.id) + "_" + r.method + "_" +
                                           r.planner + ".solution.xml"));
    }
    if (full != nullptr) *full = std::move(sim);
  } catch (const Skipped& e) {
    r.outcome = "skipped";
    r.error = e.what();
  } catch (const std::exception& e) {
    r.outcome = "error";
    r.error = e.what();
  }
  return r;
}

ScenarioResult file_error(const fs::path& file, const sim::MethodSpec& method, const std::string& planner,
                          const sim::PerceptionConfig& perception, const std::string& outcome, const std::string& error) {
  ScenarioResult r;
  r.file = file.filename().string();
  r.scenario = file.stem().string();
  r.method = method.name;
  r.planner = (!planner.empty() && !method.planner_fixed) ? planner : method.planner;
  r.perception = perception.name;
  r.outcome = outcome;
  r.error = error;
  return r;
}

}  // namespace

ScenarioResult evaluate_one(const fs::path& file, const sim::MethodSpec& method, const std::string& planner,
                            const sim::PerceptionConfig& perception, std::vector<StepTime>* steps, sim::SimulationResult* full,
                            const sim::StepObserver& observer, int record_plans_every, sim::PredictionMemo* memo,
                            int planning_problem) {
  try {
    const scenario::Scenario sc = scenario::read_scenario(file);
    if (sc.planning_problems.empty()) {
      return file_error(file, method, planner, perception, "skipped", file.string() + ": no planning problem");
    }
    const scenario::PlanningProblem* pp = &sc.planning_problems.front();
    if (planning_problem >= 0) {
      pp = nullptr;
      for (const auto& p : sc.planning_problems) {
        if (p.id == planning_problem) pp = &p;
      }
      if (pp == nullptr) {
        return file_error(file, method, planner, perception, "error",
                          file.string() + ": no planning problem " + std::to_string(planning_problem));
      }
    }
    return run_problem(sc, file, *pp, method, planner, perception, steps, full, observer, record_plans_every, memo, {});
  } catch (const std::exception& e) {
    return file_error(file, method, planner, perception, "error", e.what());
  }
}

std::vector<ScenarioResult> evaluate_file(const fs::path& file, const sim::MethodSpec& method, const std::string& planner,
                                          const sim::PerceptionConfig& perception, std::vector<StepTime>* steps,
                                          sim::PredictionMemo* memo, int planning_problem, const fs::path& solutions_dir) {
  std::vector<ScenarioResult> out;
  try {
    const scenario::Scenario sc = scenario::read_scenario(file);
    if (sc.planning_problems.empty()) {
      out.push_back(file_error(file, method, planner, perception, "skipped", file.string() + ": no planning problem"));
      return out;
    }
    for (const auto& pp : sc.planning_problems) {
      if (planning_problem >= 0 && pp.id != planning_problem) continue;
      out.push_back(run_problem(sc, file, pp, method, planner, perception, steps, nullptr, {}, 0, memo, solutions_dir));
    }
    if (out.empty()) {
      out.push_back(file_error(file, method, planner, perception, "error",
                               file.string() + ": no planning problem " + std::to_string(planning_problem)));
    }
  } catch (const std::exception& e) {
    out.push_back(file_error(file, method, planner, perception, "error", e.what()));
  }
  return out;
}

namespace {

/// What makes two files the same benchmark: the benchmark ID, every planning problem's initial
/// position, orientation and time (to the millimetre / milliradian), and the obstacle count. Format
/// versions of one scenario agree on all of them; distinct scenarios that share an ID (the OSC
/// files, all `ZAM_OpenDrive-1`; a variant with a pedestrian added) do not. Empty: no benchmark ID.
std::string benchmark_key(const pugi::xml_document& doc) {
  const pugi::xml_node root = doc.child("commonRoad");
  std::string key = root.attribute("benchmarkID").as_string();
  if (key.empty()) return key;
  const auto number = [](const pugi::xml_node& n) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", n.text().as_double());
    return std::string(buf);
  };
  int obstacles = 0;
  for (const pugi::xml_node& c : root.children()) {
    const std::string_view name = c.name();
    if (name == "obstacle" || name == "dynamicObstacle" || name == "staticObstacle") ++obstacles;
    if (name != "planningProblem") continue;
    const pugi::xml_node init = c.child("initialState");
    key += "|" + number(init.child("position").child("point").child("x")) + "," +
           number(init.child("position").child("point").child("y")) + "," +
           number(init.child("orientation").child("exact")) + "," + number(init.child("time").child("exact"));
  }
  return key + "|" + std::to_string(obstacles);
}

}  // namespace

std::vector<fs::path> drop_duplicate_benchmarks(const std::vector<fs::path>& files, std::vector<std::string>* dropped) {
  std::map<std::string, fs::path> first;
  std::vector<fs::path> kept;
  for (const fs::path& f : files) {
    pugi::xml_document doc;
    const pugi::xml_parse_result ok = doc.load_file(f.c_str());
    const std::string key = ok ? benchmark_key(doc) : "";
    if (key.empty()) {
      kept.push_back(f);
      continue;
    }
    const auto [it, inserted] = first.emplace(key, f);
    if (inserted) {
      kept.push_back(f);
    } else if (dropped != nullptr) {
      dropped->push_back(f.filename().string() + ": benchmark ID " +
                         doc.child("commonRoad").attribute("benchmarkID").as_string() + ", initial states and obstacle count duplicate " +
                         it->second.filename().string());
    }
  }
  return kept;
}

namespace {

struct Task {
  std::size_t scenario;
  std::size_t run;
};

/// Every run of scenario s, for s = first, first + stride, ...: one worker's share.
std::vector<std::size_t> worker_tasks(const std::vector<Task>& tasks, std::size_t first, std::size_t stride) {
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    if (tasks[i].scenario % stride == first) mine.push_back(i);
  }
  return mine;
}

}  // namespace

EvaluationOutput evaluate(const EvaluationRequest& req, std::ostream& progress_out) {
  const fs::path methods_file = req.methods_file.empty() ? sim::MethodRegistry::default_file() : req.methods_file;
  const sim::MethodRegistry registry = sim::MethodRegistry::load(methods_file);
  std::vector<EvaluationRun> runs = req.runs;
  if (runs.empty()) {
    for (const auto& m : req.methods) runs.push_back({m, req.planner});
  }
  std::vector<sim::MethodSpec> methods;
  for (const auto& r : runs) {
    methods.push_back(registry.spec(r.method));
    for (const auto& [k, v] : req.method_params) methods.back().params[k] = v;
  }
  if (methods.empty()) throw std::invalid_argument("evaluate: no method given");
  const sim::PerceptionConfig perception = sim::perception_preset(req.perception);

  std::vector<Task> tasks;
  for (std::size_t s = 0; s < req.scenarios.size(); ++s) {
    for (std::size_t m = 0; m < methods.size(); ++m) tasks.push_back({s, m});
  }
  const int total = static_cast<int>(tasks.size());
  core::ProgressBar bar(req.progress ? &progress_out : nullptr, total, "evaluate");
  auto show = [&](int done) { bar.update(done); };

  // One worker's share: whole scenarios, every run of a scenario in turn with one memo.
  sim::PredictionMemo memo;
  std::size_t memo_scenario = tasks.empty() ? 0 : tasks.front().scenario;
  const auto run_task = [&](std::size_t i, std::vector<ScenarioResult>& results, std::vector<StepTime>& steps) {
    const Task& t = tasks[i];
    if (t.scenario != memo_scenario) {
      memo.clear();
      memo_scenario = t.scenario;
    }
    const auto rows = evaluate_file(req.scenarios[t.scenario], methods[t.run], runs[t.run].planner, perception, &steps,
                                    req.share_predictions ? &memo : nullptr, req.planning_problem, req.solutions_dir);
    results.insert(results.end(), rows.begin(), rows.end());
  };

  EvaluationOutput out;
  const int jobs = std::max(1, std::min(req.jobs, static_cast<int>(req.scenarios.size())));
  if (jobs == 1) {
    show(0);
    for (int i = 0; i < total; ++i) {
      run_task(static_cast<std::size_t>(i), out.results, out.steps);
      show(i + 1);
    }
  } else {
    const fs::path tmp = fs::temp_directory_path() / ("uap_eval_" + std::to_string(::getpid()) + "_" +
                                                      std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
    fs::create_directories(tmp);
    progress_out.flush();
    try {
      (void)core::run_workers(
          jobs,
          [&](int j, const std::function<void()>& tick) {
            std::vector<ScenarioResult> res;
            std::vector<StepTime> st;
            for (const std::size_t i : worker_tasks(tasks, static_cast<std::size_t>(j), static_cast<std::size_t>(jobs))) {
              run_task(i, res, st);
              tick();
            }
            std::ostringstream r, s;
            write_results_csv(r, res);
            write_steps_csv(s, st);
            write_file_atomically(tmp / ("results_" + std::to_string(j) + ".csv"), r.str());
            write_file_atomically(tmp / ("steps_" + std::to_string(j) + ".csv"), s.str());
            return std::string();
          },
          show, "uap evaluate");
    } catch (const std::exception&) {
      std::error_code ec;
      fs::remove_all(tmp, ec);
      throw;
    }
    for (int j = 0; j < jobs; ++j) {
      auto r = read_results_csv(tmp / ("results_" + std::to_string(j) + ".csv"));
      auto s = read_steps_csv(tmp / ("steps_" + std::to_string(j) + ".csv"));
      out.results.insert(out.results.end(), r.begin(), r.end());
      out.steps.insert(out.steps.end(), s.begin(), s.end());
    }
    std::error_code ec;
    fs::remove_all(tmp, ec);
  }
  bar.finish();
  sort_results(out.results);
  sort_steps(out.steps);
  return out;
}

}  // namespace uap::experiments
