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

inline void set_colour(const Ctx& cr, const Rgb& c, double alpha = 1.0) { cr->set_source_rgba(c.r, c.g, c.b, alpha); }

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

/// One colour per meaning, in every picture: the ego red, obstacles blue (their predictions a
/// lighter blue), goals green, the route brown; candidate tiers teal (valid), orange (collision
/// check failed), purple (off road), grey (infeasible); the chosen trajectory black; the obstacle
/// of a collision outlined yellow.
namespace colours {
inline constexpr Rgb ego{0.85, 0.10, 0.10};
inline constexpr Rgb obstacle{0.16, 0.38, 0.75};
inline constexpr Rgb obstacle_edge{0.05, 0.15, 0.40};
inline constexpr Rgb static_obstacle{0.35, 0.35, 0.35};
inline constexpr Rgb unseen{0.93, 0.93, 0.93};
inline constexpr Rgb prediction{0.35, 0.62, 0.98};
inline constexpr Rgb goal{0.15, 0.70, 0.25};
inline constexpr Rgb goal_edge{0.10, 0.50, 0.15};
inline constexpr Rgb route{0.55, 0.35, 0.15};
inline constexpr Rgb valid{0.00, 0.55, 0.62};
inline constexpr Rgb collision_check_failed{0.95, 0.55, 0.00};
inline constexpr Rgb off_road{0.60, 0.20, 0.70};
inline constexpr Rgb infeasible{0.55, 0.55, 0.55};
inline constexpr Rgb chosen{0.0, 0.0, 0.0};
inline constexpr Rgb collision{0.95, 0.80, 0.00};
}  // namespace colours

/// Round tick positions covering [lo, hi]: multiples of a step of 1, 2 or 5 x 10^k, at most
/// `max_ticks` of them (lo <= hi; a zero-width range gets one tick).
[[nodiscard]] std::vector<double> round_ticks(double lo, double hi, int max_ticks);
/// A tick label: as few decimals as the step needs ("0.25", "10", "1.5"); steps below 10^-3
/// in %g form ("5e-05").
[[nodiscard]] std::string tick_label(double value, double step);
/// The longest of 1, 2, 5 x 10^k m that fits in `max_px` at `px_per_m` (at least 1 cm).
[[nodiscard]] double scale_bar_m(double px_per_m, double max_px);
/// A scale bar with its length ("20 m") at (x, y) (left end, picture px).
void draw_scale_bar(const Ctx& cr, double x, double y, double px_per_m, double max_px);

/// A time series of a plot: y at t; y < 0 where it was not computed.
struct Series {
  std::vector<double> t, y;
};
/// The first series before `k` equal to series[k] in every point (drawn dashed over it so both
/// stay visible), -1 when none is.
[[nodiscard]] int identical_series(const std::vector<Series>& series, std::size_t k);

void polygon_path(const Ctx& cr, const View& v, const core::Polygon2& p);
void polyline_path(const Ctx& cr, const View& v, const std::vector<core::Vec2>& p);
void trajectory_path(const Ctx& cr, const View& v, const core::Trajectory& t);
void draw_text(const Ctx& cr, double x, double y, const std::string& s, double size);

/// The road surface (grey), the lane bounds by their markings (dashed / solid / broad), and every
/// planning problem's goal region (translucent green: shapes and goal lanelets).
void draw_road(const Ctx& cr, const View& v, const scenario::Scenario& sc);

/// An obstacle's polygons at a step: its shape at its state, or the occupancy-set shapes of that step.
[[nodiscard]] std::vector<core::Polygon2> obstacle_polygons(const scenario::Obstacle& o, int step);

/// Writes the surface as PNG through a temporary file renamed into place. Throws
/// std::runtime_error naming the file.
void save_png(const Cairo::RefPtr<Cairo::ImageSurface>& surface, const std::filesystem::path& file);

}  // namespace uap::viz
