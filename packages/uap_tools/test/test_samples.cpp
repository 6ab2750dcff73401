// The shipped sample scenarios are exactly what the code builds, and each is routable.
#include "cli_run.hpp"
#include "info.hpp"
#include "samples.hpp"

#include "uap_scenario/io.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace fs = std::filesystem;

using uap::tools::testing::read_file;

TEST(Samples, CommittedFilesMatchTheGenerator) {
  const fs::path d = fs::temp_directory_path() / ("uap_samples_" + std::to_string(::getpid()));
  const auto written = uap::tools::write_sample_scenarios(d);
  ASSERT_EQ(written.size(), 3u);
  for (const auto& p : written) {
    const fs::path committed = fs::path(UAP_REPO_ROOT) / "scenarios" / "samples" / p.filename();
    ASSERT_TRUE(fs::exists(committed)) << committed << " is missing: run uap_write_samples --out scenarios/samples";
    EXPECT_EQ(read_file(p), read_file(committed)) << committed << " differs from what the generator writes";
  }
  fs::remove_all(d);
}

TEST(Samples, EverySampleReadsBackAndRoutes) {
  for (const auto& sc : uap::tools::sample_scenarios()) {
    const fs::path file = fs::path(UAP_REPO_ROOT) / "scenarios" / "samples" / (sc.benchmark_id + ".xml");
    const auto s = uap::tools::summarize(file);
    EXPECT_EQ(s.lanelets, sc.lanelets.size()) << sc.benchmark_id;
    EXPECT_EQ(s.planning_problems, 1u);
    EXPECT_TRUE(s.route_found()) << sc.benchmark_id << ": no route";
  }
}
