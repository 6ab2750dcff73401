// `uap dds-run` (DESIGN §9, §11): the closed loop as three processes over Fast DDS
// (uap_sim_node, uap_prediction_node, uap_planner_node from uap_dds). Prints the same outcome line
// and JSON as `uap run`, plus what the middleware did (aged predictions, trajectory timeouts).
#include "commands.hpp"

#include "uap_dds/launch.hpp"
#include "uap_dds/session.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

namespace uap::tools {
namespace {

namespace fs = std::filesystem;

struct DdsRunArgs {
  std::string file;
  std::string method;
  std::string planner;
  std::string perception = "ideal";
  std::string methods_file;
  std::string domain;
  std::string config;
  double startup_s = -1, prediction_deadline_s = -1, trajectory_deadline_s = -1, idle_s = -1;
  bool json = false;
  bool verbose = false;
};

int run_dds(const DdsRunArgs& a) {
  dds::LaunchRequest req;
  try {
    if (!fs::exists(a.file)) throw std::runtime_error(a.file + ": no such file");
    req.options.scenario = a.file;
    req.options.method = a.method;
    req.options.planner = a.planner;
    req.options.perception = a.perception;
    req.options.methods_file = a.methods_file;
    req.options.domain_id = a.domain.empty() ? dds::domain_id_from_environment() : dds::parse_domain_id(a.domain, "--domain");
    if (!a.config.empty()) {
      req.options.timeouts = dds::load_timeouts(a.config);
      req.timeouts_file = a.config;
    }
    for (auto [v, field, flag] : {std::tuple{a.startup_s, &req.options.timeouts.startup_s, "--startup-timeout"},
                                  std::tuple{a.prediction_deadline_s, &req.options.timeouts.prediction_deadline_s, "--prediction-deadline"},
                                  std::tuple{a.trajectory_deadline_s, &req.options.timeouts.trajectory_deadline_s, "--trajectory-deadline"},
                                  std::tuple{a.idle_s, &req.options.timeouts.idle_s, "--idle-timeout"}}) {
      if (v == -1) continue;
      if (!(v > 0)) throw std::invalid_argument(std::string(flag) + " must be > 0 s");
      *field = v;
    }
    req.verbose = a.verbose;
  } catch (const std::exception& e) {
    std::cerr << "uap dds-run: " << e.what() << "\n";
    return kBadInput;
  }
  dds::LaunchResult r;
  try {
    r = dds::launch(req);
  } catch (const std::exception& e) {
    std::cerr << "uap dds-run: " << e.what() << "\n";
    return kFailed;
  }
  for (const auto& n : r.nodes) {
    if (n.signal != 0) std::cerr << "uap dds-run: " << n.name << " was ended by signal " << n.signal << "\n";
    if (n.stopped_by_launcher) std::cerr << "uap dds-run: " << n.name << " did not exit in time and was stopped\n";
  }
  if (!r.error.empty() || !r.result.contains("outcome")) {
    std::cerr << "uap dds-run: " << (r.error.empty() ? "no result" : r.error) << "\n";
    return r.sim_exit() == dds::kNodeBadInput ? kBadInput : kFailed;
  }
  const auto& o = r.result["outcome"];
  const auto& d = r.result["dds"];
  if (a.json) {
    for (const auto& s : r.result["steps"]) std::cout << s.dump() << "\n";
    std::cout << nlohmann::json{{"outcome", o}, {"dds", d}}.dump() << "\n";
  } else {
    // The lines of `uap run`, number for number.
    std::cout << outcome_text(o);
    std::cout << "dds: " << d["cycles"].get<int>() << " cycles on domain " << d["domain"].get<int>() << ", "
              << d["aged_prediction_steps"].get<int>() << " with an aged prediction, " << d["trajectory_timeouts"].get<int>()
              << " without a trajectory (emergency braking), round trip " << d["roundtrip_ms_mean"].get<double>()
              << " ms mean\n";
  }
  return kOk;
}

}  // namespace

void add_dds_commands(CLI::App& app, std::vector<Command>& out) {
  auto a = std::make_shared<DdsRunArgs>();
  auto* c = app.add_subcommand("dds-run",
                               "run one scenario in closed loop as three processes over Fast DDS (simulator, predictor, "
                               "planner); same output as `uap run`");
  c->add_option("FILE", a->file, "CommonRoad scenario")->required();
  c->add_option("--method", a->method, "method name from scenarios/experiments/methods.yaml")->required();
  c->add_option("--planner", a->planner, "planner type (sampling|refined), for methods that take one");
  c->add_option("--perception", a->perception, "perception preset (default ideal)");
  c->add_option("--methods", a->methods_file, "methods file (default scenarios/experiments/methods.yaml)");
  c->add_option("--domain", a->domain, "DDS domain id [0, 232] (default $UAP_DDS_DOMAIN, then $ROS_DOMAIN_ID, then 0)");
  c->add_option("--config", a->config, "timeouts YAML (packages/uap_dds/config/dds.yaml)");
  c->add_option("--startup-timeout", a->startup_s, "seconds for the three processes to connect [20]");
  c->add_option("--prediction-deadline", a->prediction_deadline_s, "planner: seconds to wait for a cycle's prediction before planning with the last one, aged [5]");
  c->add_option("--trajectory-deadline", a->trajectory_deadline_s, "simulator: seconds to wait for a cycle's trajectory before emergency braking [20]");
  c->add_option("--idle-timeout", a->idle_s, "predictor / planner: seconds to wait for the next observation [60]");
  c->add_flag("--json", a->json, "print the per-step log as JSON lines, then the outcome (and the dds counters)");
  c->add_flag("--verbose", a->verbose, "the nodes log every cycle on stderr");
  out.push_back({c, [a] { return run_dds(*a); }});
}

}  // namespace uap::tools
