// An experiment plan on a Slurm cluster (`uap experiments PLAN --out DIR --slurm`): an sbatch array
// script whose task i runs `--shard i/N` into the shared DIR, a merge script that runs the plan once
// more without a shard after every task succeeded (nothing left to compute: it writes the complete
// tables, Table 1 and the cases waiting for other shards' cells), and their submission with sbatch.
#pragma once

#include "uap_experiments/experiments.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace uap::experiments {

/// What the two job scripts run and ask Slurm for.
struct SlurmRequest {
  std::filesystem::path uap_binary;    ///< absolute path of the `uap` the jobs run
  std::filesystem::path setup_script;  ///< sourced before it (install/setup.bash), "" = none
  std::filesystem::path plan;          ///< absolute path of the plan
  std::filesystem::path out;           ///< absolute DIR, shared by every task; scripts and logs in DIR/slurm/
  std::vector<std::string> options;    ///< passed to every run as they are: --quick, --jobs N, --suites A,B, --quiet
  int array_size = 1;                  ///< array tasks = shards (>= 1)
  int cpus_per_task = 1;               ///< the runs' --jobs
  std::string partition;               ///< "" = the cluster's default partition
  std::string time_limit;              ///< per job, HH:MM:SS; "" = the partition's default
};

/// Throws std::invalid_argument naming the problem: array size < 1, cpus per task < 1, a time limit
/// that is not HH:MM:SS (minutes and seconds 00-59) or is zero, a partition name with characters
/// other than letters, digits and `_.,-`, a relative path.
void check_slurm_request(const SlurmRequest& request);

/// The array job: `#SBATCH --array=1-N`, its logs DIR/slurm/shard-<job>_<task>.log, then
/// `uap experiments PLAN --out DIR OPTIONS --shard ${SLURM_ARRAY_TASK_ID}/N`.
[[nodiscard]] std::string slurm_array_script(const SlurmRequest& request);

/// The merge job: `uap experiments PLAN --out DIR OPTIONS` (no shard), log DIR/slurm/merge-<job>.log.
/// Its dependency on the array job is given when it is submitted (sbatch_merge_command).
[[nodiscard]] std::string slurm_merge_script(const SlurmRequest& request);

/// DIR/slurm/: the scripts and the jobs' logs.
[[nodiscard]] std::filesystem::path slurm_dir(const std::filesystem::path& out);

struct SlurmScripts {
  std::filesystem::path array;  ///< DIR/slurm/experiments.sbatch
  std::filesystem::path merge;  ///< DIR/slurm/merge.sbatch
};

/// Checks the request, then writes both scripts into DIR/slurm/ (each atomically).
SlurmScripts write_slurm_scripts(const SlurmRequest& request);

/// `sbatch --parsable ARRAY_SCRIPT`.
[[nodiscard]] std::vector<std::string> sbatch_array_command(const SlurmScripts& scripts);

/// `sbatch --parsable --dependency=afterok:ARRAY_JOB_ID MERGE_SCRIPT`: the merge starts once every
/// array task has succeeded.
[[nodiscard]] std::vector<std::string> sbatch_merge_command(const SlurmScripts& scripts, const std::string& array_job_id);

/// The words as one shell command line, each quoted where it needs it.
[[nodiscard]] std::string shell_command_line(const std::vector<std::string>& words);

/// Where `program` (sbatch) is on $PATH. Throws std::runtime_error saying it is not there and that
/// --dry-run writes the scripts without submitting.
[[nodiscard]] std::filesystem::path require_on_path(const std::string& program);

/// Runs an sbatch command (words[0] looked up on $PATH) and returns the job id it printed (the part
/// before ';' of --parsable's "id[;cluster]"). Throws std::runtime_error when sbatch is not on
/// $PATH, when it fails (its exit status and stderr in the message) or prints no job id.
std::string submit_sbatch(const std::vector<std::string>& words);

/// The number of cell groups of the plan (under --quick: of its quick tables): the most array tasks
/// that each have a group to compute; the default --array-size.
[[nodiscard]] int experiment_group_count(const ExperimentPlan& plan, bool quick);

}  // namespace uap::experiments
