// CommonRoad XML reading (2017a, 2018a, 2018b, 2020a) and writing (2020a), with pugixml.
#pragma once

#include "uap_scenario/model.hpp"

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace uap::scenario {

/// Bad input: the message names the file, the element (with its id or line) and the problem,
/// e.g. "scenario.xml: lanelet 12 (line 40): leftBound has 1 point, needs at least 2".
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The largest file read_scenario reads (the largest real scenarios have a few MB; the parsed
/// document needs several times the file's size in memory).
inline constexpr std::int64_t kMaxScenarioBytes = std::int64_t{256} << 20;

/// Reads a CommonRoad file of any supported version. Times in seconds (2017a/2018a) become steps;
/// old-style obstacles get their first trajectory state as the initial state. Elements the
/// product does not use (traffic signs, lights, intersections, location) are skipped on purpose.
/// Throws ScenarioError.
[[nodiscard]] Scenario read_scenario(const std::filesystem::path& file);
/// Same, from a string; `name` stands for the file in messages.
[[nodiscard]] Scenario read_scenario_string(const std::string& xml, const std::string& name);

/// Writes 2020a XML atomically (temporary file, then rename): no half-written output.
/// Throws ScenarioError when the file cannot be written.
void write_scenario(const Scenario& scenario, const std::filesystem::path& file);
[[nodiscard]] std::string write_scenario_string(const Scenario& scenario);

}  // namespace uap::scenario
