// `uap train` and `uap eval-prediction` (DESIGN §11), over uap_prediction. Training runs ensemble
// members (and whole models) in parallel worker processes, one LibTorch thread each (TOOLCHAIN §3);
// the workers report progress over pipes and the parent draws one bar with loss and ETA.
#include "commands.hpp"
#include "subcommand.hpp"

#include "uap_core/atomic_file.hpp"
#include "uap_core/progress.hpp"
#include "uap_prediction/constant_velocity.hpp"
#include "uap_prediction/dataset.hpp"
#include "uap_prediction/metrics.hpp"
#include "uap_prediction/model_config.hpp"
#include "uap_prediction/network_predictor.hpp"
#include "uap_prediction/training.hpp"
#include "uap_sim/config_paths.hpp"
#include "uap_experiments/evaluation.hpp"

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>

namespace uap::tools {
namespace {

namespace fs = std::filesystem;
namespace pr = uap::prediction;

fs::path default_models_dir() {
  const fs::path local = fs::path("packages") / "uap_prediction" / "models";
  std::error_code ec;
  if (fs::is_directory(local, ec)) return local;
  return sim::source_repo_root() / "packages" / "uap_prediction" / "models";
}

// ------------------------------------------------------------------ train
struct TrainArgs {
  std::vector<std::string> configs;
  std::string out;
  std::string data;
  int jobs = 1;
  bool quiet = false;
  std::string command_line;
};

struct ModelJob {
  pr::ModelConfig config;
  fs::path config_file;
  fs::path dir;
  std::string data_key;  // which datasets it trains on
};

struct Task {
  std::size_t model = 0;
  int member = 0;
  std::size_t units = 0;  // batches over all epochs, for the ETA
};

struct Datasets {
  pr::Dataset train, validation;
};

std::string fmt(double v, int prec = 3) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream os;
  os << std::fixed << std::setprecision(prec) << v;
  return os.str();
}

void write_model_file(const ModelJob& j, const fs::path& data_dir, const std::string& command) {
  std::string y = pr::to_yaml(j.config);
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "members" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int m = 0; m < j.config.ensemble.members; ++m) e << pr::member_dir("", m).string();
  e << YAML::EndSeq;
  e << YAML::Key << "produced_by" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "command" << YAML::Value << command;
  e << YAML::Key << "config" << YAML::Value << j.config_file.string();
  e << YAML::Key << "data" << YAML::Value << data_dir.string();
  e << YAML::Key << "generator_seed" << YAML::Value << j.config.data.generator_seed;
  e << YAML::Key << "generator_command" << YAML::Value << j.config.data.generator_command;
  e << YAML::EndMap << YAML::EndMap;
  y += std::string(e.c_str()) + "\n";
  core::write_file_atomically(j.dir / pr::kModelFile, y);
}

// Progress of the whole run: one core::ProgressBar over all batches of all tasks, the latest
// report's member, phase, epoch and losses after it; lines of their own through message().
class TrainDisplay {
 public:
  TrainDisplay(std::size_t total_units, bool quiet)
      : total_(total_units), bar_(quiet ? nullptr : &std::cerr, static_cast<int>(total_units), "train") {}
  void report(const std::string& who, std::size_t units_done_in_task, std::size_t task_slot, const pr::TrainProgress& p) {
    if (task_slot >= done_in_task_.size()) done_in_task_.resize(task_slot + 1, 0);
    done_in_task_[task_slot] = units_done_in_task;
    std::size_t done = finished_units_;
    for (const std::size_t d : done_in_task_) done += d;
    bar_.update(static_cast<int>(std::min(done, total_)), who + " " + p.phase + " epoch " + std::to_string(p.epoch + 1) + "/" +
                                                              std::to_string(p.epochs) + " loss " + fmt(p.loss) + " val " +
                                                              fmt(p.val_loss));
  }
  void task_done(std::size_t task_slot, std::size_t units, const std::string& msg) {
    if (task_slot < done_in_task_.size()) done_in_task_[task_slot] = 0;
    finished_units_ += units;
    bar_.message(msg);
  }
  void message(const std::string& line) { bar_.message(line); }

 private:
  std::size_t total_;
  core::ProgressBar bar_;
  std::size_t finished_units_ = 0;
  std::vector<std::size_t> done_in_task_;
};

/// A (done, total) progress callback that draws one core::ProgressBar (silent with --quiet).
/// Copies share the bar, as std::function copies its target.
class CountProgress {
 public:
  CountProgress(bool quiet, std::string label) : quiet_(quiet), label_(std::move(label)) {}
  void operator()(std::size_t done, std::size_t total) {
    if (quiet_) return;
    if (!*bar_) *bar_ = std::make_shared<core::ProgressBar>(&std::cerr, static_cast<int>(total), label_);
    (*bar_)->update(static_cast<int>(done));
    if (done == total) (*bar_)->finish();
  }

 private:
  bool quiet_;
  std::string label_;
  std::shared_ptr<std::shared_ptr<core::ProgressBar>> bar_ = std::make_shared<std::shared_ptr<core::ProgressBar>>();
};

std::string member_label(const ModelJob& j, int m) {
  return j.config.name + (j.config.ensemble.members > 1 ? " m" + std::to_string(m) : "");
}

int run_train(const TrainArgs& a) {
  return run_command("train", [&] {
    if (a.jobs < 1) throw std::invalid_argument("--jobs must be >= 1");
    std::vector<ModelJob> jobs;
    const fs::path out_root = a.out.empty() ? default_models_dir() : fs::path(a.out);
    for (const auto& c : a.configs) {
      ModelJob j;
      j.config_file = c;
      j.config = pr::load_model_config(c);
      j.dir = out_root / j.config.name;
      jobs.push_back(std::move(j));
    }
    // Datasets: built once per distinct sampling (cached on disk next to the scenarios).
    std::map<std::string, Datasets> data;
    std::map<std::string, fs::path> data_dir_of;
    for (auto& j : jobs) {
      const fs::path dir = a.data.empty() ? fs::path(j.config.data.scenarios) : fs::path(a.data);
      if (dir.empty()) throw std::invalid_argument(j.config_file.string() + ": data.scenarios is empty and no --data given");
      const pr::ScenarioSplit split = pr::read_split(dir);
      const std::string key = pr::cache_key(split.train, j.config.data.train, j.config.data.hold_out_rare) + "-" +
                              pr::cache_key(split.validation, j.config.data.validation, false);
      j.data_key = key;
      data_dir_of[key] = dir;
      if (data.count(key) != 0) continue;
      bool all_done = true;
      for (int m = 0; m < j.config.ensemble.members; ++m) all_done = all_done && pr::member_finished(pr::member_dir(j.dir, m));
      if (all_done) continue;
      Datasets d;
      const fs::path cache = dir / ".uap_dataset_cache";
      auto progress = [&a](const char* what) { return CountProgress(a.quiet, std::string(what) + " dataset (scenarios)"); };
      const auto t0 = std::chrono::steady_clock::now();
      d.train = pr::cached_dataset(split.train, j.config.data.train, &split, j.config.data.hold_out_rare,
                                   cache / (pr::cache_key(split.train, j.config.data.train, j.config.data.hold_out_rare) + ".bin"),
                                   progress("train"));
      d.validation = pr::cached_dataset(split.validation, j.config.data.validation, &split, false,
                                        cache / (pr::cache_key(split.validation, j.config.data.validation, false) + ".bin"),
                                        progress("validation"));
      if (!a.quiet) {
        std::cerr << "datasets: " << d.train.size() << " train / " << d.validation.size() << " validation samples from "
                  << dir.string() << " ("
                  << fmt(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1) << " s)\n";
      }
      data.emplace(key, std::move(d));
    }
    // Tasks in config order: every unfinished member.
    std::vector<Task> tasks;
    std::size_t total_units = 0;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      const ModelJob& j = jobs[i];
      for (int m = 0; m < j.config.ensemble.members; ++m) {
        if (pr::member_finished(pr::member_dir(j.dir, m))) continue;
        const pr::Dataset& tr = data.at(j.data_key).train;
        const std::size_t batches = (tr.size() + static_cast<std::size_t>(j.config.training.batch_size) - 1) /
                                    static_cast<std::size_t>(j.config.training.batch_size);
        int epochs = j.config.training.mse_epochs + j.config.training.nll_epochs;
        if (j.config.network.head == pr::HeadKind::deterministic) epochs = j.config.training.mse_epochs;
        if (j.config.training.strategy == pr::Strategy::spt) epochs = j.config.training.nll_epochs;
        tasks.push_back({i, m, batches * static_cast<std::size_t>(epochs)});
        total_units += tasks.back().units;
      }
    }
    std::vector<int> remaining(jobs.size(), 0);
    for (const Task& t : tasks) ++remaining[t.model];
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      if (remaining[i] == 0) {
        fs::create_directories(jobs[i].dir);
        if (!fs::exists(jobs[i].dir / pr::kModelFile)) write_model_file(jobs[i], data_dir_of[jobs[i].data_key], a.command_line);
        if (!a.quiet) std::cerr << jobs[i].config.name << ": finished already (" << jobs[i].dir.string() << ")\n";
      }
    }
    TrainDisplay display(total_units, a.quiet);
    const auto t_all = std::chrono::steady_clock::now();
    int failures = 0;
    auto finish_task = [&](std::size_t ti, bool ok, const std::string& msg, std::size_t slot) {
      const Task& t = tasks[ti];
      display.task_done(slot, t.units, msg);
      if (!ok) {
        ++failures;
        return;
      }
      if (--remaining[t.model] == 0) {
        write_model_file(jobs[t.model], data_dir_of[jobs[t.model].data_key], a.command_line);
        display.message(jobs[t.model].config.name + ": done -> " + jobs[t.model].dir.string());
      }
    };
    auto summary = [&](std::size_t ti) {
      const Task& t = tasks[ti];
      const fs::path md = pr::member_dir(jobs[t.model].dir, t.member);
      std::ifstream in(md / "train.json");
      nlohmann::json j;
      in >> j;
      return member_label(jobs[t.model], t.member) + ": trained in " + fmt(j.value("train_seconds", 0.0), 1) + " s, best val loss " +
             fmt(j.value("best_val_loss", 0.0), 4);
    };
    if (a.jobs == 1 || tasks.size() <= 1) {
      for (std::size_t ti = 0; ti < tasks.size(); ++ti) {
        const Task& t = tasks[ti];
        const ModelJob& j = jobs[t.model];
        const Datasets& d = data.at(j.data_key);
        const std::string who = member_label(j, t.member);
        pr::train_member(j.config, t.member, d.train, d.validation, pr::member_dir(j.dir, t.member),
                         [&](const pr::TrainProgress& p) { display.report(who, p.epoch * p.batches + p.batch, 0, p); });
        finish_task(ti, true, summary(ti), 0);
      }
    } else {
      // Worker processes: each trains one member and reports "units epoch epochs batch batches loss val phase"
      // lines over its pipe (the parent has not touched LibTorch, so forking is safe).
      struct Worker {
        pid_t pid = -1;
        int fd = -1;
        std::size_t task = 0;
        std::string buf, error;
      };
      std::vector<Worker> running;
      std::size_t next = 0;
      while (next < tasks.size() || !running.empty()) {
        while (next < tasks.size() && static_cast<int>(running.size()) < a.jobs) {
          int p[2];
          if (::pipe(p) != 0) throw std::runtime_error("uap train: pipe() failed");
          std::cout.flush();
          std::cerr.flush();
          const pid_t pid = ::fork();
          if (pid < 0) throw std::runtime_error("uap train: fork() failed");
          if (pid == 0) {
            ::close(p[0]);
            FILE* out = ::fdopen(p[1], "w");
            int rc = 0;
            try {
              const Task& t = tasks[next];
              const ModelJob& j = jobs[t.model];
              const Datasets& d = data.at(j.data_key);
              pr::train_member(j.config, t.member, d.train, d.validation, pr::member_dir(j.dir, t.member),
                               [out](const pr::TrainProgress& q) {
                                 // NaN (no validation yet) travels as -1: istream cannot read "nan".
                                 std::fprintf(out, "P %zu %d %d %zu %zu %.6g %.6g %s\n", q.epoch * q.batches + q.batch, q.epoch,
                                              q.epochs, q.batch, q.batches, q.loss,
                                              std::isfinite(q.val_loss) ? q.val_loss : -1.0, q.phase.c_str());
                                 std::fflush(out);
                               });
            } catch (const std::exception& e) {
              std::string msg = e.what();
              for (char& c : msg) c = c == '\n' ? ' ' : c;
              std::fprintf(out, "E %s\n", msg.c_str());
              rc = 1;
            }
            std::fflush(out);
            ::_exit(rc);
          }
          ::close(p[1]);
          running.push_back({pid, p[0], next, {}, {}});
          ++next;
        }
        std::vector<pollfd> fds;
        for (const Worker& w : running) fds.push_back({w.fd, POLLIN, 0});
        ::poll(fds.data(), fds.size(), 500);
        for (std::size_t wi = 0; wi < running.size();) {
          Worker& w = running[wi];
          bool eof = false;
          if (fds[wi].revents & (POLLIN | POLLHUP | POLLERR)) {
            char chunk[4096];
            const ssize_t n = ::read(w.fd, chunk, sizeof chunk);
            if (n <= 0) eof = true;
            else w.buf.append(chunk, static_cast<std::size_t>(n));
          }
          for (std::size_t nl; (nl = w.buf.find('\n')) != std::string::npos;) {
            const std::string line = w.buf.substr(0, nl);
            w.buf.erase(0, nl + 1);
            if (line.rfind("E ", 0) == 0) {
              w.error = line.substr(2);
              continue;
            }
            std::istringstream ls(line.substr(2));
            pr::TrainProgress q;
            std::size_t units = 0;
            ls >> units >> q.epoch >> q.epochs >> q.batch >> q.batches >> q.loss >> q.val_loss >> q.phase;
            if (q.val_loss == -1.0) q.val_loss = std::numeric_limits<double>::quiet_NaN();
            q.member = tasks[w.task].member;
            display.report(member_label(jobs[tasks[w.task].model], q.member), units, wi, q);
          }
          if (eof) {
            int status = 0;
            ::waitpid(w.pid, &status, 0);
            ::close(w.fd);
            const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && w.error.empty();
            const std::string label = member_label(jobs[tasks[w.task].model], tasks[w.task].member);
            finish_task(w.task, ok, ok ? summary(w.task) : label + ": FAILED: " + (w.error.empty() ? "worker died" : w.error), wi);
            running.erase(running.begin() + static_cast<std::ptrdiff_t>(wi));
            fds.erase(fds.begin() + static_cast<std::ptrdiff_t>(wi));
            continue;
          }
          ++wi;
        }
      }
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count();
    std::cout << "trained " << (tasks.size() - static_cast<std::size_t>(failures)) << " of " << tasks.size() << " member(s) in "
              << fmt(secs, 1) << " s into " << out_root.string() << (failures > 0 ? " (with failures)" : "") << "\n";
    return failures > 0 ? kFailed : kOk;
  });
}

// ------------------------------------------------------------------ eval-prediction
struct EvalArgs {
  std::vector<std::string> models;
  std::string scenarios;
  int members = 0;
  int stride = 10;
  int horizon = 0;
  int max_per_scenario = 0;
  bool no_cv = false;
  bool json = false;
  bool quiet = false;
  std::string save_label;
};

nlohmann::json metrics_json(const pr::PredictionMetrics& m) {
  return {{"samples", m.samples}, {"implausible_samples", m.implausible_samples}, {"ade", m.ade}, {"fde", m.fde}, {"nll", m.nll}, {"wade", m.wade}, {"wfde", m.wfde},
          {"wnll", m.wnll}, {"min_ade", m.min_ade}, {"min_fde", m.min_fde}, {"min_nll", m.min_nll},
          {"inside_1sigma", m.inside_1sigma}, {"inside_2sigma", m.inside_2sigma}, {"mode_entropy", m.mode_entropy}};
}

int run_eval_prediction(const EvalArgs& a) {
  return run_command("eval-prediction", [&] {
    const std::vector<fs::path> files = pr::resolve_scenarios(a.scenarios);
    struct Row {
      std::string name;
      std::string dir;
      int members = 1, modes = 1;
      pr::PredictionMetrics m;
    };
    std::vector<Row> rows;
    std::vector<std::pair<std::string, std::shared_ptr<const pr::Ensemble>>> models;
    int horizon = a.horizon;
    for (const std::string& d : a.models) {
      auto e = pr::Ensemble::load(d, a.members);
      if (horizon == 0) horizon = e->config().network.features.future_steps;
      models.emplace_back(d, std::move(e));
    }
    if (horizon == 0) horizon = 30;
    pr::PredictionEvalConfig cfg;
    cfg.horizon_steps = horizon;
    cfg.stride_steps = a.stride;
    cfg.max_samples_per_scenario = a.max_per_scenario;
    std::vector<std::string> skipped;
    auto progress = [&a](const std::string& who) { return CountProgress(a.quiet, who + " (scenarios)"); };
    if (!a.no_cv) {
      Row r;
      r.name = "CV";
      r.m = pr::evaluate_predictions(
          files, [](const scenario::Scenario&) { return std::make_unique<pr::ConstantVelocityPredictor>(); }, cfg, &skipped,
          progress("CV"));
      rows.push_back(r);
    }
    for (const auto& [dir, e] : models) {
      Row r;
      r.name = e->config().name;
      r.dir = dir;
      r.members = e->members();
      r.modes = e->config().network.predicted_modes();
      if (horizon > e->config().network.features.future_steps) {
        throw std::invalid_argument("--horizon " + std::to_string(horizon) + " exceeds model " + r.name + "'s horizon of " +
                                    std::to_string(e->config().network.features.future_steps) + " steps");
      }
      std::vector<std::string> sk;
      const auto model = e;
      r.m = pr::evaluate_predictions(
          files,
          [model](const scenario::Scenario& s) {
            return std::make_unique<pr::NetworkPredictor>(model, pr::MapSegments::from_scenario(s));
          },
          cfg, &sk, progress(r.name));
      if (skipped.empty()) skipped = sk;
      rows.push_back(r);
    }
    nlohmann::json out{{"scenarios", a.scenarios}, {"files", files.size()}, {"horizon_steps", horizon},
                       {"stride_steps", a.stride}, {"skipped", skipped}, {"rows", nlohmann::json::array()}};
    for (const Row& r : rows) {
      nlohmann::json j = metrics_json(r.m);
      j["name"] = r.name;
      j["members"] = r.members;
      j["modes"] = r.modes;
      if (!r.dir.empty()) j["model"] = r.dir;
      out["rows"].push_back(j);
      if (!a.save_label.empty() && !r.dir.empty()) {
        nlohmann::json s = j;
        s["scenarios"] = a.scenarios;
        s["files"] = files.size();
        s["horizon_steps"] = horizon;
        s["stride_steps"] = a.stride;
        fs::create_directories(fs::path(r.dir) / "metrics");
        core::write_file_atomically(fs::path(r.dir) / "metrics" / (a.save_label + ".json"), s.dump(2) + "\n");
      }
    }
    if (a.json) {
      std::cout << out.dump(2) << "\n";
      return kOk;
    }
    std::cout << "prediction metrics on " << files.size() << " scenario file(s) (" << a.scenarios << "), horizon "
              << horizon << " steps, every " << a.stride << " steps";
    if (!skipped.empty()) std::cout << "; skipped " << skipped.size() << " (dt != 0.1 s)";
    std::cout << "\n";
    std::cout << std::left << std::setw(22) << "model" << std::right << std::setw(5) << "M" << std::setw(3) << "K"
              << std::setw(8) << "samples";
    for (const char* h : {"ADE", "FDE", "NLL", "wADE", "wFDE", "wNLL", "minADE", "minFDE", "minNLL", "in1s", "in2s", "H(w)"}) {
      std::cout << std::setw(8) << h;
    }
    std::cout << "\n";
    for (const Row& r : rows) {
      const auto& m = r.m;
      std::cout << std::left << std::setw(22) << r.name << std::right << std::setw(5) << r.members << std::setw(3) << r.modes
                << std::setw(8) << m.samples;
      for (const double v : {m.ade, m.fde, m.nll, m.wade, m.wfde, m.wnll, m.min_ade, m.min_fde, m.min_nll}) {
        std::cout << std::setw(8) << fmt(v);
      }
      std::cout << std::setw(8) << fmt(m.inside_1sigma, 3) << std::setw(8) << fmt(m.inside_2sigma, 3) << std::setw(8)
                << fmt(m.mode_entropy, 3) << "\n";
    }
    std::cout << "ADE/FDE of the mixture mean (ensembles: the averaged trajectory); NLL of the whole mixture; w*/min*: "
                 "members x modes as one mixture; in1s/in2s: ground truth inside the 1/2-sigma ellipse (Gaussian: 0.393/0.865); "
                 "H(w): mode-weight entropy [nats]\n";
    return kOk;
  });
}

// ------------------------------------------------------------------ calibrate
struct CalibrateArgs {
  std::vector<std::string> models;
  std::string scenarios;
  int stride = 20;
  int max_per_scenario = 0;
  bool dry_run = false;
  bool quiet = false;
  std::string command_line;
};

// Temperature scaling: measure, on the validation split, the 1 sigma / 2 sigma calibration under
// sigma scales 0.30 .. 1.60 (relative to the model's current scale) and write the best into
// model.yaml's `calibration:` section, which NetworkPredictor applies.
int run_calibrate(const CalibrateArgs& a) {
  return run_command("calibrate", [&] {
    std::vector<double> grid;
    for (int i = 30; i <= 160; ++i) grid.push_back(i / 100.0);
    std::cout << std::left << std::setw(22) << "model" << std::right << std::setw(10) << "scale" << std::setw(10) << "new"
              << std::setw(10) << "in1s" << std::setw(10) << "in2s" << std::setw(10) << "new in1s" << std::setw(10)
              << "new in2s" << "\n";
    int failures = 0;
    for (const std::string& dir : a.models) {
      const auto model = pr::Ensemble::load(dir);
      const pr::ModelConfig& mc = model->config();
      if (mc.network.head == pr::HeadKind::deterministic) {
        std::cerr << "uap calibrate: " << dir << ": a deterministic head predicts no sigma; nothing to calibrate\n";
        ++failures;
        continue;
      }
      std::string scen = a.scenarios;
      if (scen.empty()) {
        if (mc.data.scenarios.empty()) throw std::invalid_argument(dir + ": model.yaml names no data.scenarios; pass --scenarios");
        scen = mc.data.scenarios + ":validation";
      }
      const std::vector<fs::path> files = pr::resolve_scenarios(scen);
      pr::PredictionEvalConfig cfg;
      cfg.horizon_steps = mc.network.features.future_steps;
      cfg.stride_steps = a.stride;
      cfg.max_samples_per_scenario = a.max_per_scenario;
      cfg.sigma_scale_probe = grid;
      const pr::PredictionMetrics m = pr::evaluate_predictions(
          files,
          [model](const scenario::Scenario& s) {
            return std::make_unique<pr::NetworkPredictor>(model, pr::MapSegments::from_scenario(s));
          },
          cfg, nullptr, CountProgress(a.quiet, mc.name + " (scenarios)"));
      if (m.samples == 0) throw std::invalid_argument(scen + ": no sample to calibrate on");
      const std::size_t best = pr::best_sigma_scale(m);
      const double old_scale = mc.calibration.sigma_scale;
      const double new_scale = old_scale * grid[best];
      std::cout << std::left << std::setw(22) << mc.name << std::right << std::setw(10) << fmt(old_scale, 2) << std::setw(10)
                << fmt(new_scale, 3) << std::setw(10) << fmt(m.inside_1sigma, 3) << std::setw(10) << fmt(m.inside_2sigma, 3)
                << std::setw(10) << fmt(m.probe_inside_1sigma[best], 3) << std::setw(10) << fmt(m.probe_inside_2sigma[best], 3)
                << (best == 0 || best + 1 == grid.size() ? "  (at the edge of the searched range)" : "") << "\n";
      if (a.dry_run) continue;
      const fs::path file = fs::path(dir) / pr::kModelFile;
      YAML::Node root = YAML::LoadFile(file.string());
      YAML::Node c;
      c["sigma_scale"] = new_scale;
      c["fitted_on"] = scen;
      c["validation_inside_1sigma"] = m.probe_inside_1sigma[best];
      c["validation_inside_2sigma"] = m.probe_inside_2sigma[best];
      c["command"] = a.command_line;
      root["calibration"] = c;
      YAML::Emitter em;
      em << root;
      const std::string text = std::string(em.c_str()) + "\n";
      (void)pr::parse_model_config(text, file.string());  // never write what cannot be read back
      core::write_file_atomically(file, text);
    }
    if (a.dry_run) std::cout << "(dry run: no model.yaml written)\n";
    return failures > 0 ? kBadInput : kOk;
  });
}

}  // namespace

void add_prediction_commands(CLI::App& app, std::vector<Command>& out, const std::string& command_line) {
  const auto [train, t] =
      add_command(app, out, "train", "train prediction models (single networks or deep ensembles); resumable", run_train);
  t->command_line = command_line;
  train->add_option("--config", t->configs,
                    "model config(s) (YAML, packages/uap_prediction/config/models/*.yaml); repeat for several, trained in order")
      ->required();
  train->add_option("--out", t->out, "root folder for the models (default packages/uap_prediction/models); model = OUT/<name>");
  train->add_option("--data", t->data, "scenario folder made by `uap generate` (overrides data.scenarios of the configs)");
  add_jobs_option(*train, t->jobs, "worker processes, one member each (default 1)");
  train->add_flag("--quiet", t->quiet, "no progress output");

  const auto [ev, e] = add_command(app, out, "eval-prediction",
                                   "prediction metrics (Table 1, calibration, mode entropy) for CV and models", run_eval_prediction);
  ev->add_option("--model", e->models, "model folder(s) (model.yaml + member_*/weights.pt); repeat or comma-separate")
      ->delimiter(',');
  ev->add_option("--scenarios", e->scenarios, "folder of scenarios, DIR:train|validation|test, or a list file")->required();
  ev->add_option("--members", e->members, "use only the first M members of each ensemble (default all)");
  ev->add_option("--stride", e->stride, "evaluate every this many steps (default 10)");
  ev->add_option("--horizon", e->horizon, "steps evaluated (default: the model's horizon, 30 for CV only)");
  ev->add_option("--max-samples-per-scenario", e->max_per_scenario, "cap per scenario file (default none)");
  ev->add_flag("--no-cv", e->no_cv, "leave out the CV baseline row");
  ev->add_option("--save", e->save_label, "also write each model's row to MODEL/metrics/<LABEL>.json");
  ev->add_flag("--json", e->json, "print JSON (keys: docs/cli.md)");
  ev->add_flag("--quiet", e->quiet, "no progress output");

  const auto [cal, c] = add_command(
      app, out, "calibrate",
      "fit each model's sigma scale on the validation split (temperature scaling) and record it in model.yaml", run_calibrate);
  c->command_line = command_line;
  cal->add_option("--model", c->models, "model folder(s); repeat or comma-separate")->delimiter(',')->required();
  cal->add_option("--scenarios", c->scenarios, "scenarios to fit on (default: the model's data.scenarios, validation split)");
  cal->add_option("--stride", c->stride, "evaluate every this many steps (default 20)");
  cal->add_option("--max-samples-per-scenario", c->max_per_scenario, "cap per scenario file (default none)");
  cal->add_flag("--dry-run", c->dry_run, "print the fit, write nothing");
  cal->add_flag("--quiet", c->quiet, "no progress output");
}

}  // namespace uap::tools
