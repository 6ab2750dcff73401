// Pictures of a closed-loop run (`uap run --render DIR`): scene frames (PNG) and the time-series
// plots of speed, risk (ground truth) and risk (prediction) over time, drawn with cairo.
#pragma once

#include "uap_scenario/model.hpp"
#include "uap_sim/simulator.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace uap::viz {

struct RunRenderOptions {
  int frame_every_steps = 5;   ///< a frame every this many steps, plus the last one
  int width_px = 1200;
  int height_px = 800;
  double view_ahead_m = 70.0;  ///< frames follow the ego: this far around it
  std::string title;           ///< e.g. "ZAM_UAPHighway-1_1_T-1 · witness · ideal"
};

/// Writes `frame_<step>.png` files and `timeseries.png` (three panels: speed [m/s], risk (ground
/// truth), risk (prediction); a risk panel says "not computed" while its values are -1). Returns the
/// files written. Throws std::runtime_error when a file cannot be written.
std::vector<std::filesystem::path> render_run(const scenario::Scenario& scenario, const sim::SimulationResult& result,
                                              const std::filesystem::path& dir, const RunRenderOptions& options);

/// One closed-loop run among those compared on the same scenario.
struct ComparedRun {
  std::string label;  ///< e.g. "sau_lau_eu_avgr / sampling"
  sim::SimulationResult result;
};

/// The paper's case figures for several runs of one scenario: `timeseries_png` with three panels
/// (speed [m/s], risk (ground truth), risk (prediction) over time, one colour per run, outcome in
/// the legend) and `scene_png` (the road, the goal, every obstacle's recorded path, and each run's
/// driven path in its colour, ending in a dot on success and a cross on a collision). Returns the
/// files written; throws std::runtime_error when one cannot be written or no run is given.
std::vector<std::filesystem::path> render_comparison(const scenario::Scenario& scenario, const std::vector<ComparedRun>& runs,
                                                     const std::filesystem::path& timeseries_png,
                                                     const std::filesystem::path& scene_png, const std::string& title);

}  // namespace uap::viz
