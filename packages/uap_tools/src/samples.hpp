// The small scenarios the repository ships before the generator exists: built in code, written as
// CommonRoad 2020a by the project's own writer (`uap_write_samples --out scenarios/samples`).
#pragma once

#include "uap_scenario/model.hpp"

#include <filesystem>
#include <vector>

namespace uap::tools {

/// Two-lane straight highway, two-lane curve with a lane-change goal, T-junction left turn.
[[nodiscard]] std::vector<scenario::Scenario> sample_scenarios();

/// Writes every sample as `<benchmark_id>.xml` into `dir` (created if missing); returns the paths.
std::vector<std::filesystem::path> write_sample_scenarios(const std::filesystem::path& dir);

}  // namespace uap::tools
