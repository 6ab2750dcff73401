// Starts the three node processes (posix_spawn), waits for each with a bound, collects the
// simulator's result file and cleans /dev/shm leftovers.
#include "uap_dds/launch.hpp"
#include "uap_dds/session.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace uap::dds {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

pid_t spawn(const fs::path& exe, const std::vector<std::string>& args, bool quiet_output) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (quiet_output) {
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  } else {
    posix_spawn_file_actions_adddup2(&fa, STDERR_FILENO, STDOUT_FILENO);  // node output never mixes into our stdout
  }
  pid_t pid = -1;
  const int rc = exe.is_absolute() || exe.has_parent_path()
                     ? posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ)
                     : posix_spawnp(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return -1;
  return pid;
}

void record(NodeRun& n, int status, Clock::time_point t0) {
  n.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (WIFEXITED(status)) {
    n.exited = true;
    n.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    n.signal = WTERMSIG(status);
  }
}

bool wait_until(NodeRun& n, Clock::time_point until, Clock::time_point t0) {
  for (;;) {
    int status = 0;
    const pid_t r = ::waitpid(n.pid, &status, WNOHANG);
    if (r == n.pid) {
      record(n, status, t0);
      return true;
    }
    if (r < 0) return true;  // not our child any more
    if (Clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void stop(NodeRun& n, Clock::time_point t0) {
  n.stopped_by_launcher = true;
  ::kill(n.pid, SIGTERM);
  if (!wait_until(n, Clock::now() + std::chrono::seconds(3), t0)) {
    ::kill(n.pid, SIGKILL);
    wait_until(n, Clock::now() + std::chrono::seconds(3), t0);
  }
}

std::string format_seconds(double s) {
  std::ostringstream o;
  o << s;
  return o.str();
}

}  // namespace

fs::path find_node_dir() {
  std::vector<fs::path> tried;
  std::error_code ec;
  if (const char* env = std::getenv("UAP_DDS_NODE_DIR"); env != nullptr && *env != '\0') tried.emplace_back(env);
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) tried.push_back(self.parent_path());
  tried.emplace_back(UAP_DDS_INSTALL_BIN);
  tried.emplace_back(UAP_DDS_BUILD_BIN);
  std::string where;
  for (const auto& d : tried) {
    if (fs::exists(d / "uap_sim_node", ec)) return d;
    where += (where.empty() ? "" : ", ") + d.string();
  }
  throw std::runtime_error("cannot find uap_sim_node (looked in " + where + "; set UAP_DDS_NODE_DIR)");
}

bool clean_shared_memory() {
  const pid_t pid = spawn("fastdds", {"shm", "clean"}, true);
  if (pid < 0) return false;
  NodeRun n;
  n.pid = pid;
  const auto t0 = Clock::now();
  if (!wait_until(n, t0 + std::chrono::seconds(20), t0)) {
    stop(n, t0);
    return false;
  }
  return n.exited && n.exit_code == 0;
}

std::vector<fs::path> domain_port_files(int domain_id) {
  std::vector<fs::path> out;
  const int lo = 7400 + 250 * domain_id, hi = lo + 249;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/dev/shm", ec)) {
    const std::string n = e.path().filename().string();
    std::string digits;
    for (const std::string prefix : {"fastrtps_port", "sem.fastrtps_port"}) {
      if (n.rfind(prefix, 0) != 0) continue;
      std::size_t i = prefix.size();
      while (i < n.size() && std::isdigit(static_cast<unsigned char>(n[i])) != 0) digits += n[i++];
      const std::string rest = n.substr(i);
      if (!(rest.empty() || rest == "_mutex" || rest == "_el")) digits.clear();
      break;
    }
    if (digits.empty() || digits.size() > 6) continue;
    const int port = std::stoi(digits);
    if (port >= lo && port <= hi) out.push_back(e.path());
  }
  return out;
}

int remove_domain_port_files(int domain_id) {
  int n = 0;
  std::error_code ec;
  for (const auto& p : domain_port_files(domain_id)) n += fs::remove(p, ec) ? 1 : 0;
  return n;
}

LaunchResult launch(const LaunchRequest& req) {
  LaunchResult res;
  const NodeOptions& o = req.options;
  res.domain_id = o.domain_id >= 0 ? o.domain_id : domain_id_from_environment();
  const fs::path dir = req.node_dir.empty() ? find_node_dir() : req.node_dir;
  std::error_code ec;
  const fs::path tmp = fs::temp_directory_path() /
                       ("uap_dds_" + std::to_string(::getpid()) + "_" + std::to_string(Clock::now().time_since_epoch().count()));
  fs::create_directories(tmp);
  const fs::path result_file = tmp / "result.json";

  std::vector<std::string> common = {o.scenario.string(), "--method", o.method, "--domain", std::to_string(res.domain_id),
                                     "--startup-timeout", format_seconds(o.timeouts.startup_s)};
  if (!o.planner.empty()) common.insert(common.end(), {"--planner", o.planner});
  if (!o.methods_file.empty()) common.insert(common.end(), {"--methods", o.methods_file.string()});
  if (!req.timeouts_file.empty()) common.insert(common.end(), {"--config", req.timeouts_file.string()});
  if (req.verbose) common.emplace_back("--verbose");

  std::vector<std::string> sim_args = common, pred_args = common, plan_args = common;
  sim_args.insert(sim_args.end(), {"--perception", o.perception, "--result", result_file.string(), "--trajectory-deadline",
                                   format_seconds(o.timeouts.trajectory_deadline_s)});
  pred_args.insert(pred_args.end(), {"--idle-timeout", format_seconds(o.timeouts.idle_s)});
  plan_args.insert(plan_args.end(), {"--idle-timeout", format_seconds(o.timeouts.idle_s), "--prediction-deadline",
                                     format_seconds(o.timeouts.prediction_deadline_s)});
  if (req.kill_prediction_at_cycle >= 0) pred_args.insert(pred_args.end(), {"--fault-kill-at-cycle", std::to_string(req.kill_prediction_at_cycle)});
  if (req.kill_planner_at_cycle >= 0) plan_args.insert(plan_args.end(), {"--fault-kill-at-cycle", std::to_string(req.kill_planner_at_cycle)});
  if (req.kill_sim_at_cycle >= 0) sim_args.insert(sim_args.end(), {"--fault-kill-at-cycle", std::to_string(req.kill_sim_at_cycle)});

  const auto t0 = Clock::now();
  const std::vector<std::pair<NodeRole, const std::vector<std::string>*>> plan = {
      {NodeRole::sim, &sim_args}, {NodeRole::prediction, &pred_args}, {NodeRole::planner, &plan_args}};
  for (const auto& [role, args] : plan) {
    NodeRun n;
    n.name = node_name(role);
    n.pid = spawn(dir / n.name, *args, false);
    if (n.pid < 0) {
      for (auto& started : res.nodes) stop(started, t0);
      fs::remove_all(tmp, ec);
      throw std::runtime_error("cannot start " + (dir / n.name).string());
    }
    res.nodes.push_back(n);
  }
  // The simulator bounds the run itself (every wait of it has a timeout); the outer bound (30 min
  // past startup) only guards against a process that hangs outside DDS.
  NodeRun& sim = res.nodes[0];
  const double outer_s = o.timeouts.startup_s + 1800.0;
  if (!wait_until(sim, t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(outer_s)), t0)) {
    stop(sim, t0);
  }
  // After a simulator that finished: the others got the final message (or notice it left within
  // the 3 s lease, at worst give up after their idle timeout). After one that failed (bad input,
  // no connection) nothing is coming: they get the lease and a second, then a SIGTERM.
  const double grace_s = sim.exited && sim.exit_code == kNodeOk ? o.timeouts.idle_s + 5.0 : 4.0;
  const auto grace = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(grace_s));
  for (std::size_t i = 1; i < res.nodes.size(); ++i) {
    if (!wait_until(res.nodes[i], grace, t0)) stop(res.nodes[i], t0);
  }
  std::ifstream in(result_file);
  if (in) {
    try {
      in >> res.result;
    } catch (const std::exception& e) {
      res.error = result_file.string() + ": unreadable result: " + e.what();
    }
  } else {
    res.error = "uap_sim_node wrote no result";
  }
  if (res.error.empty() && res.result.contains("error")) res.error = res.result["error"].get<std::string>();
  fs::remove_all(tmp, ec);
  if (req.clean_shm) {
    res.shm_cleaned = clean_shared_memory();
    bool killed = false;
    for (const auto& n : res.nodes) killed = killed || n.signal != 0 || n.stopped_by_launcher;
    if (killed) res.shm_ports_removed = remove_domain_port_files(res.domain_id);
  }
  return res;
}

}  // namespace uap::dds
