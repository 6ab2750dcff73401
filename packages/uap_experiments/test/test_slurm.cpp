// The Slurm job scripts of an experiment plan: the array line and the shard of each task, the
// merge's dependency on the array, partition and time only where given, the checks of the request,
// atomic writing, and an sbatch that is missing or fails.
#include "uap_experiments/slurm.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;
namespace experiments = uap::experiments;

namespace {

experiments::SlurmRequest request() {
  experiments::SlurmRequest r;
  r.uap_binary = "/opt/uap/install/bin/uap";
  r.setup_script = "/opt/uap/install/setup.bash";
  r.plan = "/opt/uap/scenarios/experiments/paper.yaml";
  r.out = "/scratch/my runs/paper";  // a space: every path is quoted
  r.options = {"--quick", "--jobs", "4", "--suites", "generated,real"};
  r.array_size = 3;
  r.cpus_per_task = 4;
  return r;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Slurm, ArrayScriptHasOneTaskPerShardAndPassesTheOptions) {
  const std::string s = experiments::slurm_array_script(request());
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0U) << s;
  EXPECT_EQ(count(s, "#SBATCH --array=1-3\n"), 1) << s;
  EXPECT_EQ(count(s, "#SBATCH --cpus-per-task=4\n"), 1) << s;
  EXPECT_EQ(count(s, "#SBATCH --output='/scratch/my runs/paper/slurm/shard-%A_%a.log'\n"), 0)
      << "#SBATCH lines are not read by a shell: no quotes";
  EXPECT_EQ(count(s, "#SBATCH --output=/scratch/my runs/paper/slurm/shard-%A_%a.log\n"), 1) << s;
  EXPECT_EQ(count(s, "source /opt/uap/install/setup.bash\nset -euo pipefail\n"), 1) << s;
  EXPECT_EQ(count(s, "/opt/uap/install/bin/uap experiments /opt/uap/scenarios/experiments/paper.yaml --out "
                     "'/scratch/my runs/paper' --quick --jobs 4 --suites generated,real --shard \"${SLURM_ARRAY_TASK_ID}/3\"\n"),
            1)
      << s;
  // no partition or time limit unless asked for: the cluster's defaults
  EXPECT_EQ(s.find("--partition"), std::string::npos) << s;
  EXPECT_EQ(s.find("--time"), std::string::npos) << s;
  // every #SBATCH line comes before the first command (sbatch stops reading them there)
  EXPECT_LT(s.rfind("#SBATCH"), s.find("source "));
}

TEST(Slurm, MergeScriptRunsThePlanOnceMoreWithoutAShard) {
  const std::string s = experiments::slurm_merge_script(request());
  EXPECT_EQ(s.find("--array"), std::string::npos) << s;
  EXPECT_EQ(s.find("--shard"), std::string::npos) << s;
  EXPECT_EQ(count(s, "#SBATCH --output=/scratch/my runs/paper/slurm/merge-%j.log\n"), 1) << s;
  EXPECT_EQ(count(s, "/opt/uap/install/bin/uap experiments /opt/uap/scenarios/experiments/paper.yaml --out "
                     "'/scratch/my runs/paper' --quick --jobs 4 --suites generated,real\n"),
            1)
      << s;
}

TEST(Slurm, PartitionAndTimeLinesOnlyWhereGiven) {
  experiments::SlurmRequest r = request();
  r.partition = "gpu-long";
  r.time_limit = "12:30:00";
  r.setup_script.clear();
  for (const std::string& s : {experiments::slurm_array_script(r), experiments::slurm_merge_script(r)}) {
    EXPECT_EQ(count(s, "#SBATCH --partition=gpu-long\n"), 1) << s;
    EXPECT_EQ(count(s, "#SBATCH --time=12:30:00\n"), 1) << s;
    EXPECT_EQ(s.find("source "), std::string::npos) << s;
  }
}

TEST(Slurm, MergeIsSubmittedAfterTheArraySucceeded) {
  const experiments::SlurmScripts s{"/d/slurm/experiments.sbatch", "/d/slurm/merge.sbatch"};
  EXPECT_EQ(experiments::sbatch_array_command(s), (std::vector<std::string>{"sbatch", "--parsable", "/d/slurm/experiments.sbatch"}));
  EXPECT_EQ(experiments::sbatch_merge_command(s, "4711"),
            (std::vector<std::string>{"sbatch", "--parsable", "--dependency=afterok:4711", "/d/slurm/merge.sbatch"}));
  EXPECT_EQ(experiments::shell_command_line({"sbatch", "a b", "it's", "x=1"}), "sbatch 'a b' 'it'\\''s' x=1");
}

TEST(Slurm, BadRequestsAreRefusedNamingTheProblem) {
  const auto message = [](const experiments::SlurmRequest& r) {
    try {
      experiments::check_slurm_request(r);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  experiments::SlurmRequest r = request();
  EXPECT_EQ(message(r), "accepted");
  r.array_size = 0;
  EXPECT_NE(message(r).find("--array-size 0: must be >= 1"), std::string::npos) << message(r);
  for (const std::string bad : {"2h", "1:00", "01:60:00", "01:00:75", "a:00:00", "00:00:00", "1-00:00:00", " 01:00:00"}) {
    r = request();
    r.time_limit = bad;
    EXPECT_NE(message(r).find("--time '" + bad + "'"), std::string::npos) << bad << ": " << message(r);
  }
  for (const std::string good : {"01:00:00", "100:59:59", "0:00:01"}) {
    r = request();
    r.time_limit = good;
    EXPECT_EQ(message(r), "accepted") << good;
  }
  r = request();
  r.partition = "long\n#SBATCH --mem=1T";
  EXPECT_NE(message(r).find("--partition"), std::string::npos) << message(r);
  r = request();
  r.out = "relative/dir";
  EXPECT_NE(message(r).find("--out 'relative/dir' is not an absolute path"), std::string::npos) << message(r);
}

TEST(Slurm, ScriptsAreWrittenIntoTheSlurmFolderAndNothingOnBadInput) {
  const fs::path dir = fs::temp_directory_path() / ("uap_slurm_scripts_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  experiments::SlurmRequest r = request();
  r.out = dir;
  r.time_limit = "1:2:3";
  EXPECT_THROW((void)experiments::write_slurm_scripts(r), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir)) << "bad input left " << dir;
  r.time_limit.clear();
  const experiments::SlurmScripts s = experiments::write_slurm_scripts(r);
  EXPECT_EQ(s.array, dir / "slurm/experiments.sbatch");
  EXPECT_EQ(s.merge, dir / "slurm/merge.sbatch");
  EXPECT_EQ(read(s.array), experiments::slurm_array_script(r));
  EXPECT_EQ(read(s.merge), experiments::slurm_merge_script(r));
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir / "slurm")) ++files;
  EXPECT_EQ(files, 2) << "no temporary files left";
  fs::remove_all(dir);
}

// sbatch missing from PATH, and an sbatch that fails: the message says which and what it said.
TEST(Slurm, SubmitNamesAMissingOrFailingSbatch) {
  const fs::path dir = fs::temp_directory_path() / ("uap_slurm_path_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string saved = std::getenv("PATH") != nullptr ? std::getenv("PATH") : "";
  ::setenv("PATH", dir.c_str(), 1);
  try {
    (void)experiments::submit_sbatch({"sbatch", "--parsable", "x.sbatch"});
    ADD_FAILURE() << "no sbatch on PATH, and no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("sbatch not found on PATH"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--dry-run"), std::string::npos) << e.what();
  }
  // a stand-in that behaves like sbatch refusing a job (exit 1, the reason on stderr)
  {
    std::ofstream f(dir / "sbatch");
    f << "#!/bin/sh\necho 'sbatch: error: Batch job submission failed: Invalid partition name specified' >&2\nexit 1\n";
  }
  fs::permissions(dir / "sbatch", fs::perms::owner_all);
  try {
    (void)experiments::submit_sbatch({"sbatch", "--parsable", "x.sbatch"});
    ADD_FAILURE() << "a failing sbatch, and no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("sbatch --parsable x.sbatch failed (exit status 1): sbatch: error: Batch job "
                                         "submission failed: Invalid partition name specified"),
              std::string::npos)
        << e.what();
  }
  {
    std::ofstream f(dir / "sbatch");
    f << "#!/bin/sh\necho '812;cluster'\n";
  }
  EXPECT_EQ(experiments::submit_sbatch({"sbatch", "--parsable", "x.sbatch"}), "812");
  ::setenv("PATH", saved.c_str(), 1);
  fs::remove_all(dir);
}

}  // namespace
