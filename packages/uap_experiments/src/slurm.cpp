// The Slurm job scripts of an experiment plan (an array of shards, then a merge) and their
// submission with sbatch.
#include "uap_experiments/slurm.hpp"

#include "uap_experiments/metrics.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace fs = std::filesystem;

namespace uap::experiments {

namespace {

// A word the shell reads as itself: quoted unless it is made of characters that need none.
std::string shell_word(const std::string& w) {
  static const std::regex plain(R"([A-Za-z0-9_@%+=:,./-]+)");
  if (!w.empty() && std::regex_match(w, plain)) return w;
  std::string out = "'";
  for (const char c : w) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

// The #SBATCH lines both jobs share: partition and time only where given.
std::string common_directives(const SlurmRequest& r) {
  std::string out = "#SBATCH --cpus-per-task=" + std::to_string(r.cpus_per_task) + "\n";
  if (!r.partition.empty()) out += "#SBATCH --partition=" + r.partition + "\n";
  if (!r.time_limit.empty()) out += "#SBATCH --time=" + r.time_limit + "\n";
  return out;
}

// The environment (install/setup.bash where there is one), then the shell's strict mode.
std::string prologue(const SlurmRequest& r) {
  std::string out;
  // colcon's setup scripts read unset variables: sourced before `set -u`
  if (!r.setup_script.empty()) out += "source " + shell_word(r.setup_script.string()) + "\n";
  out += "set -euo pipefail\n";
  return out;
}

// `uap experiments PLAN --out DIR OPTIONS`, every word quoted as needed.
std::string experiments_command(const SlurmRequest& r) {
  std::vector<std::string> words = {r.uap_binary.string(), "experiments", r.plan.string(), "--out", r.out.string()};
  words.insert(words.end(), r.options.begin(), r.options.end());
  return shell_command_line(words);
}

std::string read_whole(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string trimmed(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  std::size_t start = 0;
  while (start < s.size() && std::isspace(static_cast<unsigned char>(s[start]))) ++start;
  return s.substr(start);
}

// A temporary file for a child's stdout or stderr, removed when this goes.
struct CaptureFile {
  std::string path;
  CaptureFile() {
    std::string pattern = (fs::temp_directory_path() / "uap-sbatch-XXXXXX").string();
    const int fd = ::mkstemp(pattern.data());
    if (fd < 0) throw std::runtime_error("cannot create a temporary file for sbatch's output: " + std::string(std::strerror(errno)));
    ::close(fd);
    path = pattern;
  }
  ~CaptureFile() { ::unlink(path.c_str()); }
  CaptureFile(const CaptureFile&) = delete;
  CaptureFile& operator=(const CaptureFile&) = delete;
};

}  // namespace

void check_slurm_request(const SlurmRequest& r) {
  if (r.array_size < 1) {
    throw std::invalid_argument("--array-size " + std::to_string(r.array_size) + ": must be >= 1 (array tasks = shards)");
  }
  if (r.cpus_per_task < 1) throw std::invalid_argument("--jobs " + std::to_string(r.cpus_per_task) + ": must be >= 1");
  if (!r.time_limit.empty()) {
    static const std::regex hms(R"(([0-9]+):([0-5][0-9]):([0-5][0-9]))");
    std::smatch m;
    if (!std::regex_match(r.time_limit, m, hms)) {
      throw std::invalid_argument("--time '" + r.time_limit + "': expected HH:MM:SS (minutes and seconds 00-59), e.g. 02:30:00");
    }
    if (std::stol(m[1]) == 0 && m[2] == "00" && m[3] == "00") {
      throw std::invalid_argument("--time '" + r.time_limit + "': a time limit of zero (leave --time out for the partition's default)");
    }
  }
  static const std::regex partition_name(R"([A-Za-z0-9_.,-]+)");
  if (!r.partition.empty() && !std::regex_match(r.partition, partition_name)) {
    throw std::invalid_argument("--partition '" + r.partition + "': a partition name is letters, digits and _ . , - only");
  }
  for (const auto& [what, p] : {std::pair{"the uap binary", r.uap_binary}, std::pair{"the plan", r.plan},
                                std::pair{"--out", r.out}}) {
    if (p.empty() || !p.is_absolute()) {
      throw std::invalid_argument(std::string("slurm: ") + what + " '" + p.string() + "' is not an absolute path");
    }
  }
  if (!r.setup_script.empty() && !r.setup_script.is_absolute()) {
    throw std::invalid_argument("slurm: the setup script '" + r.setup_script.string() + "' is not an absolute path");
  }
}

fs::path slurm_dir(const fs::path& out) { return out / "slurm"; }

std::string slurm_array_script(const SlurmRequest& r) {
  const std::string n = std::to_string(r.array_size);
  std::string s = "#!/bin/bash\n";
  s += "# uap experiments on Slurm (written by uap experiments --slurm): array task i of " + n +
       " runs --shard i/" + n + " into the shared output folder; finished cells are skipped.\n";
  s += "#SBATCH --job-name=uap-experiments\n";
  s += "#SBATCH --array=1-" + n + "\n";
  s += "#SBATCH --output=" + (slurm_dir(r.out) / "shard-%A_%a.log").string() + "\n";
  s += common_directives(r);
  s += prologue(r);
  s += experiments_command(r) + " --shard \"${SLURM_ARRAY_TASK_ID}/" + n + "\"\n";
  return s;
}

std::string slurm_merge_script(const SlurmRequest& r) {
  std::string s = "#!/bin/bash\n";
  s += "# uap experiments on Slurm (written by uap experiments --slurm): after every shard succeeded, the plan once\n"
       "# more without a shard: nothing left to compute, it writes the complete tables (and the cases that waited\n"
       "# for other shards' cells).\n";
  s += "#SBATCH --job-name=uap-experiments-merge\n";
  s += "#SBATCH --output=" + (slurm_dir(r.out) / "merge-%j.log").string() + "\n";
  s += common_directives(r);
  s += prologue(r);
  s += experiments_command(r) + "\n";
  return s;
}

SlurmScripts write_slurm_scripts(const SlurmRequest& r) {
  check_slurm_request(r);
  const fs::path dir = slurm_dir(r.out);
  fs::create_directories(dir);
  SlurmScripts s{dir / "experiments.sbatch", dir / "merge.sbatch"};
  write_file_atomically(s.array, slurm_array_script(r));
  write_file_atomically(s.merge, slurm_merge_script(r));
  return s;
}

std::vector<std::string> sbatch_array_command(const SlurmScripts& s) { return {"sbatch", "--parsable", s.array.string()}; }

std::vector<std::string> sbatch_merge_command(const SlurmScripts& s, const std::string& array_job_id) {
  return {"sbatch", "--parsable", "--dependency=afterok:" + array_job_id, s.merge.string()};
}

std::string shell_command_line(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) {
    if (!out.empty()) out += ' ';
    out += shell_word(w);
  }
  return out;
}

fs::path require_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "");
  for (std::string d; std::getline(dirs, d, ':');) {
    const fs::path candidate = fs::path(d.empty() ? "." : d) / program;
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  throw std::runtime_error(program + " not found on PATH (Slurm's client commands, Debian package slurm-client); "
                           "--dry-run writes the job scripts and prints the sbatch commands without submitting");
}

std::string submit_sbatch(const std::vector<std::string>& words) {
  if (words.empty()) throw std::invalid_argument("submit_sbatch: no command");
  const fs::path program = require_on_path(words.front());
  const CaptureFile out, err;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.path.c_str(), O_WRONLY | O_TRUNC, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.path.c_str(), O_WRONLY | O_TRUNC, 0);
  std::vector<std::string> args = words;
  args.front() = program.string();
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  const std::string line = shell_command_line(words);
  if (rc != 0) throw std::runtime_error(line + ": cannot start: " + std::strerror(rc));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(line + ": waitpid: " + std::strerror(errno));
  }
  const std::string stdout_text = trimmed(read_whole(out.path));
  const std::string stderr_text = trimmed(read_whole(err.path));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string how = WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                              : "killed by signal " + std::to_string(WTERMSIG(status));
    throw std::runtime_error(line + " failed (" + how + "): " + (stderr_text.empty() ? "(no message on stderr)" : stderr_text));
  }
  const std::string id = stdout_text.substr(0, stdout_text.find(';'));
  static const std::regex job_id(R"([0-9]+)");
  if (!std::regex_match(id, job_id)) {
    throw std::runtime_error(line + " printed no job id (stdout '" + stdout_text + "', stderr '" + stderr_text + "')");
  }
  return id;
}

int experiment_group_count(const ExperimentPlan& plan, bool quick) {
  ExperimentPlan active = plan;
  active.tables.clear();
  for (const auto& t : plan.tables) {
    if (!quick || t.in_quick) active.tables.push_back(t);
  }
  const auto cells = experiment_cells(active);
  return static_cast<int>(experiment_groups(active, cells).size());
}

}  // namespace uap::experiments
