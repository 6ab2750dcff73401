// CommonRoad solution files (<CommonRoadSolution> with one <ksTrajectory> of <ksState>s): the witness
// ego's trajectory written beside every generated scenario, and read back by the `witness` method.
#pragma once

#include "uap_core/geometry.hpp"
#include "uap_core/vehicle.hpp"

#include <filesystem>
#include <stdexcept>
#include <string>

namespace uap::generator {

/// Bad or unreadable solution file; the message names the file and the element.
class SolutionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A kinematic single-track (KS) trajectory for one planning problem.
struct Solution {
  std::string benchmark_id;   ///< the scenario's benchmarkID (without the KS2:SM1: prefix)
  int planning_problem_id = -1;
  int vehicle_type = 2;       ///< CommonRoad vehicle type (2 = BMW 320i)
  double dt_s = 0.1;
  /// Centre states at steps 0, 1, ... (time t_s = step * dt). In the file, positions are the rear
  /// axle (the KS model's reference point); reading and writing convert.
  core::Trajectory trajectory;
  int first_step = 0;         ///< time step of trajectory.states[0]
  std::string processor = "uap_sim generator (witness ego)";  ///< the processor_name attribute
  double computation_time_s = 0.0;  ///< the computation_time attribute (planning time of the run)
};

/// CommonRoad-style benchmark id of a solution: "KS2:SM1:<scenario id>:2020a".
[[nodiscard]] std::string solution_benchmark_id(const Solution& s);

/// Writes atomically (temporary file, then rename). Throws SolutionError.
void write_solution(const Solution& solution, const std::filesystem::path& file);
[[nodiscard]] std::string write_solution_string(const Solution& solution);
/// Throws SolutionError naming the file and element.
[[nodiscard]] Solution read_solution(const std::filesystem::path& file);
[[nodiscard]] Solution read_solution_string(const std::string& xml, const std::string& name);

/// Where the solution of a scenario file lives: `<dir>/<stem>.solution.xml`.
[[nodiscard]] std::filesystem::path solution_path_for(const std::filesystem::path& scenario_file);
/// True for files named `*.solution.xml` (skipped when listing scenarios).
[[nodiscard]] bool is_solution_file(const std::filesystem::path& file);

}  // namespace uap::generator
