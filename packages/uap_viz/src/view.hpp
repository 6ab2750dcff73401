// The one view and road painter of every picture (scenes, run frames, case figures): world metres
// (y up) to picture pixels (y down), polygon / polyline paths, text, colours, the road surface with
// its lane markings and the goal regions, obstacles' shapes at a step, atomic PNG output.
#pragma once

#include "uap_core/geometry.hpp"
#include "uap_core/obstacle_type.hpp"
#include "uap_scenario/model.hpp"

#include <cairomm/context.h>
#include <cairomm/surface.h>

#include <filesystem>
#include <string>
#include <vector>

namespace uap::viz {

using Ctx = Cairo::RefPtr<Cairo::Context>;

struct Rgb {
  double r, g, b;
};

/// World (m, y up) to picture (px, y down): px = origin_x + (x - x0) scale, py = origin_y - (y - y0) scale.
class View {
 public:
  /// The box [xmin, xmax] x [ymin, ymax] grown by `margin_m`, scaled to fit max_w_px x max_h_px
  /// (scale clamped to [0.05, 40] px/m), below a title band of `title_px`.
  [[nodiscard]] static View fit(double xmin, double ymin, double xmax, double ymax, int max_w_px, int max_h_px,
                                double margin_m, int title_px);
  /// `scale` px/m around the world point (cx, cy) at the middle of a w_px x h_px picture.
  [[nodiscard]] static View centred(double cx, double cy, double scale, int w_px, int h_px);

  [[nodiscard]] double px(double x) const { return origin_x_ + (x - x0_) * scale_; }
  [[nodiscard]] double py(double y) const { return origin_y_ - (y - y0_) * scale_; }
  [[nodiscard]] double scale() const { return scale_; }
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }

 private:
  double x0_ = 0, y0_ = 0, origin_x_ = 0, origin_y_ = 0, scale_ = 1;
  int width_ = 0, height_ = 0;
};

void polygon_path(const Ctx& cr, const View& v, const core::Polygon2& p);
void polyline_path(const Ctx& cr, const View& v, const std::vector<core::Vec2>& p);
void trajectory_path(const Ctx& cr, const View& v, const core::Trajectory& t);
void draw_text(const Ctx& cr, double x, double y, const std::string& s, double size);
[[nodiscard]] Rgb obstacle_colour(core::ObstacleType t);

/// The road surface (grey), the lane bounds by their markings (dashed / solid / broad), and every
/// planning problem's goal region (translucent green: shapes and goal lanelets).
void draw_road(const Ctx& cr, const View& v, const scenario::Scenario& sc);

/// An obstacle's polygons at a step: its shape at its state, or the occupancy-set shapes of that step.
[[nodiscard]] std::vector<core::Polygon2> obstacle_polygons(const scenario::Obstacle& o, int step);

/// Writes the surface as PNG through a temporary file renamed into place. Throws
/// std::runtime_error naming the file.
void save_png(const Cairo::RefPtr<Cairo::ImageSurface>& surface, const std::filesystem::path& file);

}  // namespace uap::viz
