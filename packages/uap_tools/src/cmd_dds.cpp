// `uap dds-run` (DESIGN §9, §11): the closed loop as three processes over Fast DDS
// (uap_sim_node, uap_prediction_node, uap_planner_node from uap_dds). Prints the same outcome line
// and JSON as `uap run`, plus what the middleware did (aged predictions, trajectory timeouts).
#include "commands.hpp"
#include "subcommand.hpp"

#include "uap_dds/launch.hpp"
#include "uap_dds/nodes.hpp"
#include "uap_dds/session.hpp"
#include "uap_scenario/io.hpp"
#include "uap_sim/methods.hpp"
#include "uap_sim/perception.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <filesystem>
#include <iostream>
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
  double startup_s = -1, prediction_deadline_s = -1, trajectory_deadline_s = -1, idle_s = -1;  ///< -1: not given
  bool json = false;
  bool verbose = false;
};

/// The timeout options: each one given replaces its field of the timeouts (from --config, else the defaults).
struct TimeoutOption {
  const char* flag;
  double DdsRunArgs::*given;
  double dds::NodeTimeouts::*field;
  const char* help;
};

constexpr std::array<TimeoutOption, 4> kTimeoutOptions{{
    {"--startup-timeout", &DdsRunArgs::startup_s, &dds::NodeTimeouts::startup_s, "seconds for the three processes to connect [20]"},
    {"--prediction-deadline", &DdsRunArgs::prediction_deadline_s, &dds::NodeTimeouts::prediction_deadline_s,
     "planner: seconds to wait for a cycle's prediction before planning with the last one, aged [5]"},
    {"--trajectory-deadline", &DdsRunArgs::trajectory_deadline_s, &dds::NodeTimeouts::trajectory_deadline_s,
     "simulator: seconds to wait for a cycle's trajectory before emergency braking [20]"},
    {"--idle-timeout", &DdsRunArgs::idle_s, &dds::NodeTimeouts::idle_s,
     "predictor / planner: seconds to wait for the next observation [60]"},
}};

int run_dds(const DdsRunArgs& a) {
  dds::LaunchRequest req;
  try {
    if (!fs::exists(a.file)) throw std::runtime_error(a.file + ": no such file");
    // What the nodes would find wrong, found here: otherwise a bad scenario or planner ends one node
    // at once and the others wait out the start-up timeout and blame the domain id (exit 1 after 20 s).
    check_planner_type(a.planner);
    const scenario::Scenario sc = scenario::read_scenario(a.file);
    if (sc.planning_problems.empty()) throw std::runtime_error(a.file + ": no planning problem");
    const auto reg = sim::MethodRegistry::load(a.methods_file.empty() ? sim::MethodRegistry::default_file() : fs::path(a.methods_file));
    (void)sim::instantiate(reg.spec(a.method), {&sc, a.file, sc.planning_problems.front().id}, a.planner);
    (void)sim::perception_preset(a.perception);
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
    for (const TimeoutOption& t : kTimeoutOptions) {
      const double v = a.*t.given;
      if (v == -1) continue;
      if (!(v > 0)) throw std::invalid_argument(std::string(t.flag) + " must be > 0 s");
      req.options.timeouts.*t.field = v;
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
  const auto [c, a] = add_command(app, out, "dds-run",
                                  "run one scenario in closed loop as three processes over Fast DDS (simulator, predictor, "
                                  "planner); same output as `uap run`", run_dds);
  add_scenario_option(*c, a->file);
  add_method_option(*c, a->method);
  add_planner_option(*c, a->planner);
  add_perception_option(*c, a->perception);
  add_methods_file_option(*c, a->methods_file);
  c->add_option("--domain", a->domain, "DDS domain id [0, 232] (default $UAP_DDS_DOMAIN, then $ROS_DOMAIN_ID, then 0)");
  c->add_option("--config", a->config, "timeouts YAML (packages/uap_dds/config/dds.yaml)");
  for (const TimeoutOption& t : kTimeoutOptions) c->add_option(t.flag, a->*t.given, t.help);
  c->add_flag("--json", a->json, "print the per-step log as JSON lines, then the outcome (and the dds counters)");
  c->add_flag("--verbose", a->verbose, "the nodes log every cycle on stderr");
}

}  // namespace uap::tools
