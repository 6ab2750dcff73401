// `uap render`: draws a scenario at a time step to PNG or SVG with cairo.
#pragma once

#include "uap_scenario/model.hpp"

#include <filesystem>

namespace uap::viz {

struct RenderOptions {
  int step = 0;             ///< time step whose obstacle states are drawn
  int max_width_px = 1600;  ///< the picture is scaled to fit inside max_width_px x max_height_px
  int max_height_px = 1200;
  bool draw_route = true;   ///< the first planning problem's route centre line
};

/// Renders lanelets, obstacles at the step, the ego start and the goal region. The format follows
/// the extension (.png or .svg; anything else throws std::invalid_argument). Written atomically.
void render_scenario(const scenario::Scenario& scenario, const std::filesystem::path& out,
                     const RenderOptions& options);

}  // namespace uap::viz
