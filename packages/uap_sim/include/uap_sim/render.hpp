// Pictures of a closed-loop run (`uap run --render DIR`): scene frames (PNG) and the time-series
// plots of speed, risk (ground truth) and risk (prediction) over time, drawn with cairo.
#pragma once

#include "uap_scenario/model.hpp"
#include "uap_sim/simulator.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace uap::sim {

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
std::vector<std::filesystem::path> render_run(const scenario::Scenario& scenario, const SimulationResult& result,
                                              const std::filesystem::path& dir, const RunRenderOptions& options);

}  // namespace uap::sim
