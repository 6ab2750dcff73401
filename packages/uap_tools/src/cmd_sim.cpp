// `uap generate`, `uap run`, `uap evaluate`, `uap merge-results` (DESIGN §11), over uap_sim.
#include "commands.hpp"
#include "subcommand.hpp"

#include "uap_scenario/io.hpp"
#include "uap_experiments/cases.hpp"
#include "uap_experiments/evaluation.hpp"
#include "uap_experiments/experiments.hpp"
#include "uap_generator/generator.hpp"
#include "uap_sim/methods.hpp"
#include "uap_experiments/metrics.hpp"
#include "uap_viz/run_render.hpp"
#include "uap_experiments/run_log.hpp"
#include "uap_experiments/slurm.hpp"
#include "uap_sim/simulator.hpp"
#include "uap_generator/solution.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

namespace uap::tools {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string x; std::getline(ss, x, ',');) {
    if (!x.empty()) out.push_back(x);
  }
  return out;
}

// ------------------------------------------------------------------ generate
struct GenerateArgs {
  std::string out;
  int count = 0;
  std::uint64_t seed = 1;
  std::string kinds;
  std::string preset;
  std::string config;
  int jobs = 1;
  bool quiet = false;
};

int run_generate(const GenerateArgs& a) {
  return run_command("generate", [&] {
    generator::DatasetRequest req;
    req.out = a.out;
    req.seed = a.seed;
    req.jobs = a.jobs;  // >= 1: add_jobs_option checks it
    req.kinds = generator::parse_kinds(a.kinds);
    req.config = a.config.empty() ? generator::GeneratorConfig{} : generator::load_generator_config(a.config);
    if (!a.preset.empty()) {
      if (a.preset != "paper") throw std::invalid_argument("--preset '" + a.preset + "': the only preset is 'paper'");
      req.count = a.count > 0 ? a.count : 2000;  // the paper's dataset: 2000 scenarios, 3:1:1
    } else {
      if (a.count < 1) throw std::invalid_argument("--count N (N >= 1) is required without --preset");
      req.count = a.count;
    }
    const auto entries = generator::generate_dataset(req, a.quiet ? nullptr : &std::cerr);
    std::map<std::string, int> per_kind, per_split;
    int rare = 0;
    for (const auto& e : entries) {
      ++per_kind[std::string(generator::to_string(e.kind))];
      ++per_split[e.split];
      rare += e.rare.empty() ? 0 : 1;
    }
    std::cout << "wrote " << entries.size() << " scenarios (+ solutions) to " << a.out << ":";
    for (const auto& [k, n] : per_kind) std::cout << " " << k << " " << n;
    std::cout << "\nsplit (split.json): train " << per_split["train"] << ", validation " << per_split["validation"]
              << ", test " << per_split["test"] << "; " << rare
              << " with rare behaviours (manifest.csv)\n";
    return kOk;
  });
}

// ------------------------------------------------------------------ run
struct RunArgs {
  std::string file;
  std::string method;
  std::string planner;
  std::string perception = "ideal";
  std::string render;
  std::string methods_file;
  std::string solution;
  std::string lattice;
  int planning_problem = -1;
  bool json = false;
};

int run_run(const RunArgs& a) {
  return run_command("run", [&] {
    check_planner_type(a.planner);
    const auto reg = sim::MethodRegistry::load(a.methods_file.empty() ? sim::MethodRegistry::default_file() : fs::path(a.methods_file));
    sim::MethodSpec method = reg.spec(a.method);
    if (!a.lattice.empty()) method.params["lattice"] = a.lattice;
    const sim::PerceptionConfig perception = sim::perception_preset(a.perception);
    if (!fs::exists(a.file)) throw std::runtime_error(a.file + ": no such file");
    sim::SimulationResult full;
    const viz::RunRenderOptions defaults;
    const experiments::ScenarioResult r = experiments::evaluate_one(a.file, method, a.planner, perception, nullptr, &full, {},
                                                    a.render.empty() ? 0 : defaults.frame_every_steps, nullptr,
                                                    a.planning_problem);
    if (r.outcome == "error" || r.outcome == "skipped") {
      std::cerr << "uap run: " << r.error << "\n";
      return kBadInput;
    }
    const nlohmann::json outcome = experiments::outcome_json(a.file, r);
    if (!a.solution.empty()) {
      const auto sc = scenario::read_scenario(a.file);
      generator::Solution sol;
      sol.benchmark_id = sc.benchmark_id;
      sol.planning_problem_id = r.planning_problem;
      sol.dt_s = sc.dt;
      sol.trajectory = full.driven;
      sol.first_step = full.driven.states.empty() ? 0 : static_cast<int>(std::lround(full.driven.states.front().t_s / sc.dt));
      sol.processor = "uap " + r.method + " (" + r.planner + " planner, " + r.perception + " perception)";
      sol.computation_time_s = 1e-3 * full.plan_ms_mean * full.planned_steps;
      generator::write_solution(sol, a.solution);
      if (!a.json) std::cout << "wrote the driven trajectory as a CommonRoad solution to " << a.solution << "\n";
    }
    if (!a.render.empty()) {
      fs::create_directories(a.render);
      std::ostringstream log;
      for (const auto& s : full.steps) log << experiments::step_json(s).dump() << "\n";
      log << nlohmann::json{{"outcome", outcome}}.dump() << "\n";
      core::write_file_atomically(fs::path(a.render) / "steps.jsonl", log.str());
      const auto sc = scenario::read_scenario(a.file);
      viz::RunRenderOptions ro;
      ro.title = r.scenario + " · " + r.method + " · " + r.perception;
      const auto files = viz::render_run(sc, full, a.render, ro);
      if (!a.json) std::cout << "wrote " << a.render << "/steps.jsonl and " << files.size() << " pictures\n";
    }
    if (a.json) {
      for (const auto& s : full.steps) std::cout << experiments::step_json(s).dump() << "\n";
      std::cout << nlohmann::json{{"outcome", outcome}}.dump() << "\n";
    } else {
      std::cout << outcome_text(outcome);
    }
    return kOk;
  });
}

// ------------------------------------------------------------------ compare
struct CompareArgs {
  std::string file;
  std::string methods;
  std::string planners;
  std::string perception = "ideal";
  std::string out;
  std::string methods_file;
  bool json = false;
};

int run_compare(const CompareArgs& a) {
  return run_command("compare", [&] {
    experiments::CaseRequest q;
    q.scenario = a.file;
    q.perception = a.perception;
    q.methods_file = a.methods_file;
    const std::vector<std::string> methods = split_list(a.methods);
    std::vector<std::string> planners = split_list(a.planners);
    if (methods.empty()) throw std::invalid_argument("--method: give at least one method");
    for (const std::string& p : planners) check_planner_type(p);
    if (planners.empty()) planners.push_back("");
    for (const std::string& m : methods) {
      for (const std::string& p : planners) q.runs.push_back({planners.size() > 1 ? m + " / " + p : m, m, p});
    }
    q.out = a.out.empty() ? fs::path("out/compare") / fs::path(a.file).stem() : fs::path(a.out);
    const experiments::CaseReport rep = experiments::run_case(q);
    if (a.json) {
      std::ifstream in(q.out / "case.json");
      std::cout << in.rdbuf();
    } else {
      const std::string title = fs::path(a.file).stem().string() + " · " + a.perception;
      std::cout << experiments::case_markdown(rep, title) << "\nwrote";
      for (const auto& f : rep.files) std::cout << " " << f.string();
      std::cout << "\n";
    }
    return kOk;
  });
}

// ------------------------------------------------------------------ evaluate / merge
struct EvaluateArgs {
  std::string scenarios;
  std::string methods;
  std::string planner;
  std::string perception = "ideal";
  int jobs = 1;
  std::string shard;
  std::string out = "out/evaluate";
  std::string methods_file;
  std::string solutions;
  std::string lattice;
  std::string split;
  int planning_problem = -1;
  bool keep_duplicates = false;
  bool json = false;
  bool quiet = false;
};

void print_summary(const std::vector<experiments::Summary>& s, const std::vector<experiments::ScenarioResult>& results,
                   bool json) {
  if (json) {
    std::cout << experiments::summary_json(s).dump(2) << "\n";
  } else {
    experiments::write_summary_markdown(std::cout, s, results);
  }
}

int run_evaluate(const EvaluateArgs& a) {
  return run_command("evaluate", [&] {
    check_planner_type(a.planner);
    experiments::EvaluationRequest req;
    req.scenarios = a.split.empty() ? experiments::list_scenarios(a.scenarios)
                                    : experiments::split_scenarios(a.scenarios, a.split);
    // Every file is read once before anything runs: a bad one stops here with exit 2 and its message,
    // not as an error row after hours of the others.
    for (const auto& f : req.scenarios) (void)scenario::read_scenario(f);
    std::vector<std::string> dropped;
    if (!a.keep_duplicates) req.scenarios = experiments::drop_duplicate_benchmarks(req.scenarios, &dropped);
    for (const auto& d : dropped) std::cerr << "uap evaluate: dropped " << d << "\n";
    if (!dropped.empty()) {
      std::cerr << "uap evaluate: " << dropped.size() << " files dropped as duplicate benchmark IDs (--keep-duplicates keeps them)\n";
    }
    if (!a.shard.empty()) {
      int i = 0, n = 0;
      experiments::parse_shard(a.shard, i, n);
      req.scenarios = experiments::shard(req.scenarios, i, n);
    }
    req.methods = split_list(a.methods);
    req.planner = a.planner;
    req.perception = a.perception;
    req.jobs = a.jobs;  // >= 1: add_jobs_option checks it
    req.methods_file = a.methods_file;
    req.progress = !a.quiet;
    req.planning_problem = a.planning_problem;
    req.solutions_dir = a.solutions;
    if (!a.lattice.empty()) req.method_params["lattice"] = a.lattice;
    const auto out = experiments::evaluate(req, std::cerr);
    const auto summaries = experiments::write_result_dir(a.out, out.results, out.steps);
    print_summary(summaries, out.results, a.json);
    if (!a.json) std::cout << "\nresults in " << a.out << "/ (results.csv, steps.csv, summary.json, summary.md)\n";
    int errors = 0;
    for (const auto& r : out.results) {
      if (r.outcome == "error") {
        ++errors;
        std::cerr << "uap evaluate: " << r.file << " (" << r.method << "): " << r.error << "\n";
      } else if (r.outcome == "skipped") {
        std::cerr << "uap evaluate: skipped " << r.file << " (" << r.method << "): " << r.error << "\n";
      }
    }
    return errors == 0 ? kOk : kFailed;
  });
}

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out;
  bool json = false;
};

int run_merge(const MergeArgs& a) {
  return run_command("merge-results", [&] {
    std::vector<experiments::ScenarioResult> results;
    std::vector<experiments::StepTime> steps;
    for (const auto& d : a.dirs) experiments::read_result_dir(d, results, steps);
    std::set<std::tuple<std::string, std::string, std::string, std::string>> seen;
    for (const auto& r : results) {
      if (!seen.insert({r.method, r.planner, r.perception, r.file + "#" + std::to_string(r.planning_problem)}).second) {
        throw std::runtime_error("scenario " + r.file + " (" + r.method + ", " + r.planner + ", " + r.perception +
                                 ") is in more than one shard");
      }
    }
    const auto summaries = experiments::write_result_dir(a.out, results, steps);
    print_summary(summaries, results, a.json);
    if (!a.json) std::cout << "\nmerged " << a.dirs.size() << " result folders into " << a.out << "/\n";
    return kOk;
  });
}

struct ExperimentsArgs {
  std::string plan;
  std::string out;
  bool quick = false;
  int jobs = 1;
  std::string shard;
  bool quiet = false;
  bool tables_only = false;
  std::vector<std::string> suites;
  bool slurm = false;
  int array_size = 0;  ///< 0 = one task per cell group
  std::string partition;
  std::string time_limit;
  bool dry_run = false;
};

// --slurm: the shards as an sbatch array into the shared DIR, then the merge once they all succeeded.
int submit_experiments(const ExperimentsArgs& a, const experiments::ExperimentPlan& plan) {
  experiments::SlurmRequest q;
  q.uap_binary = fs::canonical("/proc/self/exe");
  // install/bin/uap: the jobs source install/setup.bash (colcon's environment) first
  const fs::path setup = q.uap_binary.parent_path().parent_path() / "setup.bash";
  if (fs::exists(setup)) q.setup_script = setup;
  q.plan = fs::absolute(a.plan).lexically_normal();
  q.out = fs::absolute(a.out).lexically_normal();
  if (a.quick) q.options.push_back("--quick");
  q.options.insert(q.options.end(), {"--jobs", std::to_string(a.jobs)});
  if (!a.suites.empty()) {
    std::string list;
    for (const auto& s : a.suites) list += (list.empty() ? "" : ",") + s;
    q.options.insert(q.options.end(), {"--suites", list});
  }
  if (a.quiet) q.options.push_back("--quiet");
  q.array_size = a.array_size > 0 ? a.array_size : std::max(1, experiments::experiment_group_count(plan, a.quick));
  q.cpus_per_task = a.jobs;
  q.partition = a.partition;
  q.time_limit = a.time_limit;
  experiments::check_slurm_request(q);
  for (const auto& name : a.suites) {
    if (std::none_of(plan.suites.begin(), plan.suites.end(), [&](const auto& s) { return s.name == name; })) {
      throw std::invalid_argument("--suites names '" + name + "', which the plan does not have");
    }
  }
  // before anything is written: without sbatch nothing can be submitted
  if (!a.dry_run) (void)experiments::require_on_path("sbatch");
  const bool out_existed = fs::exists(q.out);
  const experiments::SlurmScripts scripts = experiments::write_slurm_scripts(q);
  const fs::path tables = q.out / (a.quick ? "tables-quick" : "tables");
  const auto print_scripts = [&] {
    std::cout << "wrote " << scripts.array.string() << " (" << q.array_size << " array tasks, task i runs --shard i/"
              << q.array_size << ") and " << scripts.merge.string() << "\n";
  };
  // the merge's dependency names the array's job id, which only the first sbatch knows
  const std::string merge_by_hand = "sbatch --parsable \"--dependency=afterok:${array%%;*}\" " +
                                    experiments::shell_command_line({scripts.merge.string()});
  if (a.dry_run) {
    print_scripts();
    std::cout << "dry run, nothing submitted; to submit:\n"
              << "  array=$(" << experiments::shell_command_line(experiments::sbatch_array_command(scripts)) << ")\n"
              << "  " << merge_by_hand << "\n"
              << "logs in " << experiments::slurm_dir(q.out).string() << "/; tables in " << tables.string()
              << "/ once the merge job finished\n";
    return kOk;
  }
  std::string array_id;
  try {
    array_id = experiments::submit_sbatch(experiments::sbatch_array_command(scripts));
  } catch (const std::exception&) {
    // nothing was submitted: leave nothing behind either
    std::error_code ec;
    fs::remove(scripts.array, ec);
    fs::remove(scripts.merge, ec);
    fs::remove(experiments::slurm_dir(q.out), ec);  // only when empty
    if (!out_existed) fs::remove(q.out, ec);
    throw;
  }
  print_scripts();
  std::string merge_id;
  try {
    merge_id = experiments::submit_sbatch(experiments::sbatch_merge_command(scripts, array_id));
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string(e.what()) + "; the array job " + array_id +
                             " was submitted and runs the shards: submit the merge with `array=" + array_id + "; " +
                             merge_by_hand + "`");
  }
  std::cout << "array job " << array_id << " (" << q.array_size << " tasks)\n"
            << "merge job " << merge_id << " (starts after every task of " << array_id << " succeeded)\n"
            << "logs in " << experiments::slurm_dir(q.out).string() << "/ (shard-" << array_id << "_<task>.log, merge-"
            << merge_id << ".log); tables in " << tables.string() << "/ once job " << merge_id << " finished (squeue -j "
            << array_id << "," << merge_id << ")\n";
  return kOk;
}

int run_experiments(const ExperimentsArgs& a) {
  return run_command("experiments", [&]() -> int {
    const experiments::ExperimentPlan plan = experiments::load_experiment_plan(a.plan);
    if (a.slurm) return submit_experiments(a, plan);
    experiments::ExperimentOptions o;
    o.out = a.out;
    o.quick = a.quick;
    o.jobs = a.jobs;  // >= 1: add_jobs_option checks it
    o.progress = !a.quiet;
    o.tables_only = a.tables_only;
    o.suites = a.suites;
    if (!a.shard.empty()) experiments::parse_shard(a.shard, o.shard_index, o.shard_count);
    const experiments::ExperimentReport rep = experiments::run_experiments(plan, o, std::cerr);
    for (const auto& t : rep.tables) {
      if (t.extension() != ".md") continue;
      std::ifstream in(t);
      std::cout << in.rdbuf() << "\n";
    }
    for (const auto& c : rep.cases) {
      std::ifstream in(c / "case.md");
      std::cout << in.rdbuf() << "\n";
    }
    std::cout << "cells: " << rep.cells_total << " in the plan, " << rep.cells_run << " run now, " << rep.cells_reused
              << " finished before, " << rep.cells_missing << " left to other shards or absent suites\n"
              << "tables in " << (fs::path(a.out) / (a.quick ? "tables-quick" : "tables")).string() << "/\n";
    if (!rep.cases.empty()) {
      std::cout << "case figures (timeseries.png, scene.png) in " << (fs::path(a.out) / (a.quick ? "cases-quick" : "cases")).string()
                << "/<case>/\n";
    }
    return kOk;
  });
}

}  // namespace

std::string outcome_text(const nlohmann::json& o) {
  std::ostringstream out;
  out << o.at("scenario").get<std::string>() << " (planning problem " << o.at("planning_problem").get<int>()
      << "): " << o.at("outcome").get<std::string>() << " at step " << o.at("outcome_step").get<int>();
  if (!o.at("collision_obstacle").is_null()) out << " (obstacle " << o.at("collision_obstacle").get<int>() << ")";
  out << ", mean speed " << o.at("mean_speed_mps").get<double>() << " m/s, " << o.at("steps").get<int>()
      << " planned steps, plan " << o.at("plan_ms_mean").get<double>() << " ms mean\n";
  if (o.at("outcome").get<std::string>() != "success") {
    out << "why: " << o.at("failure_cause").get<std::string>();
    if (!o.at("goal_distance_m").is_null()) {
      out << "; closest to the goal " << o.at("goal_distance_m").get<double>() << " m";
      const auto failed = o.at("goal_failed").get<std::string>();
      if (!failed.empty()) out << ", failing there: " << failed;
    }
    out << "\n";
  }
  const auto note = o.at("note").get<std::string>();
  if (!note.empty()) out << "note: " << note << "\n";
  return out.str();
}

void add_sim_commands(CLI::App& app, std::vector<Command>& out) {
  const auto [gen, g] = add_command(app, out, "generate",
                                    "generate CommonRoad 2020a scenarios with traffic, witness solutions and a 3:1:1 split",
                                    run_generate);
  gen->add_option("--out", g->out, "output folder")->required();
  gen->add_option("--count", g->count, "number of scenarios (required unless --preset)");
  gen->add_option("--seed", g->seed, "dataset seed; the same seed gives the same files");
  gen->add_option("--kinds", g->kinds, "comma list of highway,merge,intersection,tjunction (default: all, round robin)");
  gen->add_option("--preset", g->preset, "'paper': the paper-sized dataset, 2000 scenarios split 3:1:1");
  add_jobs_option(*gen, g->jobs);
  gen->add_option("--config", g->config, "generator parameters (YAML, see packages/uap_generator/config/generator.yaml)");
  gen->add_flag("--quiet", g->quiet, "no progress bar");

  const auto [run, r] = add_command(app, out, "run", "run one scenario in closed loop; per-step log and pictures", run_run);
  add_scenario_option(*run, r->file);
  add_method_option(*run, r->method);
  add_planner_option(*run, r->planner);
  add_perception_option(*run, r->perception,
                        "perception preset (ideal, occlusion, noise_0.01, noise_0.1, noise_0.2, occlusion_noise_0.2)");
  run->add_option("--render", r->render, "folder for steps.jsonl, frame_<step>.png and timeseries.png");
  add_methods_file_option(*run, r->methods_file);
  run->add_option("--solution", r->solution, "write the driven trajectory as a CommonRoad solution file (KS2:SM1)");
  run->add_option("--planning-problem", r->planning_problem, "planning problem id (default: the first)");
  run->add_option("--lattice", r->lattice, "sampling lattice preset: paper or goal_directed (default: the method's, else goal_directed)");
  run->add_flag("--json", r->json, "print the per-step log as JSON lines, then the outcome");

  const auto [cmp, c] = add_command(
      app, out, "compare",
      "run several methods on one scenario: outcome table, speed / risk plots and the driven paths (case figures)", run_compare);
  add_scenario_option(*cmp, c->file);
  cmp->add_option("--method", c->methods, "method names, comma separated")->required();
  cmp->add_option("--planner", c->planners, "planner type(s), comma separated (sampling,refined: each method with each)");
  add_perception_option(*cmp, c->perception);
  cmp->add_option("--out", c->out, "folder for timeseries.png, scene.png, case.json, case.md (default out/compare/<scenario>)");
  add_methods_file_option(*cmp, c->methods_file);
  cmp->add_flag("--json", c->json, "print case.json instead of the table");

  const auto [ev, e] = add_command(app, out, "evaluate", "evaluate scenarios x methods; results.csv, summary.json, summary.md",
                                   run_evaluate);
  ev->add_option("--scenarios", e->scenarios, "folder of scenarios (*.xml), one scenario file (.xml), or a list file: one path per line, "
                 "a relative one read against the list's folder (not the working directory), # comments")->required();
  ev->add_option("--method", e->methods, "method name(s), comma separated")->required();
  add_planner_option(*ev, e->planner);
  add_perception_option(*ev, e->perception);
  add_jobs_option(*ev, e->jobs);
  ev->add_option("--split", e->split, "only this split of a generated dataset folder (train, validation or test), as its split.json lists it")
      ->check(CLI::IsMember({"train", "validation", "test"}));
  ev->add_option("--shard", e->shard, "i/n: evaluate the i-th of n disjoint parts");
  ev->add_option("--out", e->out, "result folder (default out/evaluate)");
  add_methods_file_option(*ev, e->methods_file);
  ev->add_option("--solutions", e->solutions, "folder for every run's CommonRoad solution file");
  ev->add_option("--lattice", e->lattice, "sampling lattice preset for every method: paper or goal_directed (default: the method's, else goal_directed)");
  ev->add_option("--planning-problem", e->planning_problem, "only this planning problem id (default: each as its own row)");
  ev->add_flag("--keep-duplicates", e->keep_duplicates, "keep files whose benchmark ID an earlier file has");
  ev->add_flag("--json", e->json, "print summary.json instead of the table");
  ev->add_flag("--quiet", e->quiet, "no progress bar");

  const auto [mg, m] = add_command(app, out, "merge-results", "combine the result folders of shards", run_merge);
  mg->add_option("DIR", m->dirs, "result folders written by uap evaluate --shard")->required();
  mg->add_option("--out", m->out, "merged result folder")->required();
  mg->add_flag("--json", m->json, "print summary.json instead of the table");

  const auto [xp, x] = add_command(
      app, out, "experiments", "run an experiment plan (scenarios/experiments/paper.yaml): every table as Markdown + CSV",
      run_experiments);
  xp->add_option("FILE", x->plan, "experiment plan (YAML)")->required();
  xp->add_option("--out", x->out, "output folder: cells/, suites/, tables/ (finished cells are reused)")->required();
  xp->add_flag("--quick", x->quick, "a few scenarios per suite and the tables marked quick (CI)");
  add_jobs_option(*xp, x->jobs);
  CLI::Option* shard =
      xp->add_option("--shard", x->shard, "i/n: run the i-th of n disjoint sets of cell groups (tables show what is present)");
  xp->add_option("--suites", x->suites, "run only these suites of the plan (comma-separated; the others count as absent)")
      ->delimiter(',');
  xp->add_flag("--quiet", x->quiet, "no progress bars");
  CLI::Option* tables_only = xp->add_flag("--tables-only", x->tables_only,
                                          "compute nothing (no cell, Table 1 or case): write the tables from what DIR holds");
  CLI::Option* slurm = xp->add_flag("--slurm", x->slurm,
                                    "submit to Slurm: an sbatch array of shards into DIR, then a merge job (scripts and logs in DIR/slurm/)");
  slurm->excludes(shard)->excludes(tables_only);
  const CLI::Validator at_least_one(
      [](std::string& v) {
        int n = 0;
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
        if (ec == std::errc() && end == v.data() + v.size() && n >= 1) return std::string();
        return "must be a whole number >= 1 (array tasks = shards), got '" + v + "'";
      },
      "N >= 1");
  xp->add_option("--array-size", x->array_size, "with --slurm: array tasks = shards (default: one per cell group)")
      ->check(at_least_one)
      ->needs(slurm);
  xp->add_option("--partition", x->partition, "with --slurm: the partition (default: the cluster's)")->needs(slurm);
  xp->add_option("--time", x->time_limit, "with --slurm: time limit of each job, HH:MM:SS (default: the partition's)")
      ->needs(slurm);
  xp->add_flag("--dry-run", x->dry_run, "with --slurm: write the job scripts and print the sbatch commands, submit nothing")
      ->needs(slurm);
}

}  // namespace uap::tools
