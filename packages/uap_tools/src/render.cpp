// Scenario rendering with cairomm: lanelets, obstacles at step k, ego start, goal region, route.
#include "render.hpp"

#include "uap_core/atomic_file.hpp"
#include "uap_core/occupancy.hpp"
#include "uap_core/vehicle.hpp"
#include "uap_scenario/routing.hpp"

#include <cairomm/context.h>
#include <cairomm/surface.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace uap::tools {
namespace {

using core::Polygon2;
using core::Vec2;

struct Rgb {
  double r, g, b;
};

Rgb obstacle_colour(core::ObstacleType t) {
  using core::ObstacleType;
  switch (t) {
    case ObstacleType::car:
    case ObstacleType::taxi:
    case ObstacleType::priority_vehicle: return {0.16, 0.38, 0.75};
    case ObstacleType::truck:
    case ObstacleType::bus: return {0.45, 0.25, 0.65};
    case ObstacleType::pedestrian: return {0.90, 0.55, 0.05};
    case ObstacleType::bicycle:
    case ObstacleType::motorcycle: return {0.10, 0.60, 0.55};
    default: return {0.35, 0.35, 0.35};
  }
}

/// World (m, y up) to picture (px, y down).
class View {
 public:
  View(double xmin, double ymin, double xmax, double ymax, const RenderOptions& o) {
    const double margin_m = 5.0;
    xmin_ = xmin - margin_m;
    ymax_ = ymax + margin_m;
    const double w = (xmax - xmin) + 2 * margin_m;
    const double h = (ymax - ymin) + 2 * margin_m;
    scale_ = std::min(o.max_width_px / w, o.max_height_px / h);
    scale_ = std::clamp(scale_, 0.05, 40.0);
    width_ = std::max(64, static_cast<int>(std::ceil(w * scale_)));
    height_ = std::max(64, static_cast<int>(std::ceil(h * scale_))) + kTitle;
  }
  [[nodiscard]] double px(double x) const { return (x - xmin_) * scale_; }
  [[nodiscard]] double py(double y) const { return (ymax_ - y) * scale_ + kTitle; }
  [[nodiscard]] double scale() const { return scale_; }
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  static constexpr int kTitle = 28;

 private:
  double xmin_ = 0, ymax_ = 0, scale_ = 1;
  int width_ = 0, height_ = 0;
};

void polygon_path(const Cairo::RefPtr<Cairo::Context>& cr, const View& v, const Polygon2& p) {
  if (p.empty()) return;
  cr->move_to(v.px(p[0].x()), v.py(p[0].y()));
  for (std::size_t i = 1; i < p.size(); ++i) cr->line_to(v.px(p[i].x()), v.py(p[i].y()));
  cr->close_path();
}

void polyline_path(const Cairo::RefPtr<Cairo::Context>& cr, const View& v, const std::vector<Vec2>& p) {
  if (p.empty()) return;
  cr->move_to(v.px(p[0].x()), v.py(p[0].y()));
  for (std::size_t i = 1; i < p.size(); ++i) cr->line_to(v.px(p[i].x()), v.py(p[i].y()));
}

void bound_line(const Cairo::RefPtr<Cairo::Context>& cr, const View& v, const std::vector<Vec2>& pts,
                const std::string& marking) {
  polyline_path(cr, v, pts);
  const bool dashed = marking == "dashed" || marking == "broad_dashed";
  const bool broad = marking == "broad_solid" || marking == "broad_dashed";
  if (dashed) {
    cr->set_dash(std::vector<double>{6.0, 6.0}, 0.0);
  } else {
    cr->unset_dash();
  }
  cr->set_line_width(broad ? 2.0 : 1.0);
  cr->set_source_rgb(0.45, 0.45, 0.45);
  cr->stroke();
  cr->unset_dash();
}

/// Obstacle polygons at a step: the shape at its state, or the occupancy-set shapes of that step.
std::vector<Polygon2> obstacle_polygons(const scenario::Obstacle& o, int step) {
  std::vector<Polygon2> out;
  if (const auto st = o.state_at(step)) {
    out.push_back(scenario::shape_polygon(o.shape, st->position, st->orientation));
    return out;
  }
  for (const auto& occ : o.occupancy_set) {
    if (!occ.time.contains(step)) continue;
    for (const auto& sh : occ.shapes) out.push_back(scenario::shape_polygon(sh, Vec2::Zero(), 0.0));
  }
  return out;
}

void draw_text(const Cairo::RefPtr<Cairo::Context>& cr, double x, double y, const std::string& s, double size) {
  cr->select_font_face("sans", Cairo::ToyFontFace::Slant::NORMAL, Cairo::ToyFontFace::Weight::NORMAL);
  cr->set_font_size(size);
  cr->move_to(x, y);
  cr->show_text(s);
}

void draw(const Cairo::RefPtr<Cairo::Context>& cr, const View& v, const scenario::Scenario& sc,
          const RenderOptions& o) {
  cr->set_source_rgb(1, 1, 1);
  cr->paint();
  cr->set_line_join(Cairo::Context::LineJoin::ROUND);

  // Road surface first, then the bounds on top.
  for (const auto& [id, l] : sc.lanelets) {
    polygon_path(cr, v, core::lanelet_polygon(l.left_bound, l.right_bound));
    cr->set_source_rgb(0.86, 0.86, 0.86);
    cr->fill();
  }
  for (const auto& [id, l] : sc.lanelets) {
    bound_line(cr, v, l.left_bound, l.left_marking);
    bound_line(cr, v, l.right_bound, l.right_marking);
  }

  // Goal regions (translucent green) and the route of the first problem.
  for (const auto& pp : sc.planning_problems) {
    for (const auto& g : pp.goals) {
      if (!g.position) continue;
      for (const auto& sh : g.position->shapes) polygon_path(cr, v, scenario::shape_polygon(sh, Vec2::Zero(), 0.0));
      for (int ref : g.position->lanelets) {
        const auto& l = sc.lanelet(ref);
        polygon_path(cr, v, core::lanelet_polygon(l.left_bound, l.right_bound));
      }
      cr->set_source_rgba(0.15, 0.70, 0.25, 0.35);
      cr->fill_preserve();
      cr->set_source_rgb(0.10, 0.50, 0.15);
      cr->set_line_width(1.5);
      cr->stroke();
    }
  }
  if (o.draw_route && !sc.planning_problems.empty()) {
    if (const auto route = scenario::find_route(sc, sc.planning_problems.front())) {
      polyline_path(cr, v, route->center_line);
      cr->set_source_rgba(0.10, 0.30, 0.90, 0.8);
      cr->set_line_width(2.0);
      cr->set_dash(std::vector<double>{10.0, 4.0}, 0.0);
      cr->stroke();
      cr->unset_dash();
    }
  }

  // Obstacles at the step.
  const double label = std::clamp(v.scale() * 1.6, 8.0, 14.0);
  for (const auto& ob : sc.obstacles) {
    const auto polys = obstacle_polygons(ob, o.step);
    const Rgb c = ob.role == scenario::ObstacleRole::dynamic_obstacle ? obstacle_colour(ob.type) : Rgb{0.3, 0.3, 0.3};
    for (const auto& p : polys) {
      polygon_path(cr, v, p);
      cr->set_source_rgba(c.r, c.g, c.b, 0.75);
      cr->fill_preserve();
      cr->set_source_rgb(c.r * 0.6, c.g * 0.6, c.b * 0.6);
      cr->set_line_width(1.0);
      cr->stroke();
    }
    if (!polys.empty() && v.scale() >= 2.0) {
      Vec2 c0 = Vec2::Zero();
      for (const auto& q : polys.front()) c0 += q;
      c0 /= static_cast<double>(polys.front().size());
      cr->set_source_rgb(0.1, 0.1, 0.1);
      draw_text(cr, v.px(c0.x()) + 4, v.py(c0.y()) - 4, std::to_string(ob.id), label);
    }
  }

  // Ego start: a BMW 320i footprint at each planning problem's initial state, with a heading tick.
  const core::VehicleParameters ego;
  for (const auto& pp : sc.planning_problems) {
    core::State s;
    s.x = pp.initial_state.position.x();
    s.y = pp.initial_state.position.y();
    s.yaw = pp.initial_state.orientation;
    const auto box = core::footprint(s, ego.length_m, ego.width_m);
    polygon_path(cr, v, box.polygon());
    cr->set_source_rgba(0.90, 0.20, 0.15, 0.85);
    cr->fill_preserve();
    cr->set_source_rgb(0.55, 0.05, 0.05);
    cr->set_line_width(1.2);
    cr->stroke();
    const Vec2 tip = box.center + box.heading() * (ego.length_m * 0.9);
    cr->move_to(v.px(box.center.x()), v.py(box.center.y()));
    cr->line_to(v.px(tip.x()), v.py(tip.y()));
    cr->stroke();
  }

  // Title and a 10 m scale bar.
  char title[256];
  std::snprintf(title, sizeof title, "%s  (%s)  step %d, t = %.2f s   red: ego start  green: goal  blue: route",
                sc.benchmark_id.c_str(), sc.version.c_str(), o.step, o.step * sc.dt);
  cr->set_source_rgb(0, 0, 0);
  draw_text(cr, 8, 19, title, 13);
  const double bar_m = v.scale() * 10.0 > 30.0 ? 10.0 : 100.0;
  const double x0 = 10, y0 = v.height() - 12.0;
  cr->move_to(x0, y0);
  cr->line_to(x0 + bar_m * v.scale(), y0);
  cr->set_line_width(3.0);
  cr->stroke();
  draw_text(cr, x0, y0 - 6, std::to_string(static_cast<int>(bar_m)) + " m", 11);
}

}  // namespace

void render_scenario(const scenario::Scenario& sc, const std::filesystem::path& out, const RenderOptions& o) {
  const std::string ext = out.extension().string();
  if (ext != ".png" && ext != ".svg") {
    throw std::invalid_argument(out.string() + ": unsupported picture format '" + ext + "' (use .png or .svg)");
  }
  if (o.step < 0) throw std::invalid_argument("--step must be >= 0, got " + std::to_string(o.step));

  double xmin = std::numeric_limits<double>::infinity(), ymin = xmin;
  double xmax = -xmin, ymax = -xmin;
  auto grow = [&](const Vec2& p) {
    xmin = std::min(xmin, p.x());
    ymin = std::min(ymin, p.y());
    xmax = std::max(xmax, p.x());
    ymax = std::max(ymax, p.y());
  };
  for (const auto& [id, l] : sc.lanelets) {
    for (const auto& p : l.left_bound) grow(p);
    for (const auto& p : l.right_bound) grow(p);
  }
  for (const auto& pp : sc.planning_problems) grow(pp.initial_state.position);
  for (const auto& ob : sc.obstacles) {
    for (const auto& poly : obstacle_polygons(ob, o.step)) {
      for (const auto& p : poly) grow(p);
    }
  }
  if (!std::isfinite(xmin)) {
    throw std::invalid_argument(sc.benchmark_id + ": nothing to draw (no lanelets, obstacles or planning problems)");
  }
  const View view(xmin, ymin, xmax, ymax, o);

  core::write_file_atomically(out, [&](const std::filesystem::path& tmp) {
    if (ext == ".svg") {
      auto surface = Cairo::SvgSurface::create(tmp.string(), view.width(), view.height());
      auto cr = Cairo::Context::create(surface);
      draw(cr, view, sc, o);
      cr.reset();
      surface->finish();
    } else {
      auto surface = Cairo::ImageSurface::create(Cairo::Surface::Format::ARGB32, view.width(), view.height());
      auto cr = Cairo::Context::create(surface);
      draw(cr, view, sc, o);
      surface->write_to_png(tmp.string());
    }
  });
}

}  // namespace uap::tools
