// Scenario rendering with cairomm: lanelets, obstacles at step k, ego start, goal region, route.
#include "uap_viz/scene_render.hpp"

#include "view.hpp"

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

namespace uap::viz {
namespace {

using core::Polygon2;
using core::Vec2;

constexpr int kTitlePx = 28;  // the title band above the map

void draw(const Ctx& cr, const View& v, const scenario::Scenario& sc,
          const RenderOptions& o) {
  cr->set_source_rgb(1, 1, 1);
  cr->paint();
  cr->set_line_join(Cairo::Context::LineJoin::ROUND);

  draw_road(cr, v, sc);
  if (o.draw_route && !sc.planning_problems.empty()) {
    if (const auto route = scenario::find_route(sc, sc.planning_problems.front())) {
      polyline_path(cr, v, route->center_line);
      set_colour(cr, colours::route, 0.8);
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
    const Rgb c = ob.role == scenario::ObstacleRole::dynamic_obstacle ? colours::obstacle : colours::static_obstacle;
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
      // The id, and the type where it is not a car (one colour for every obstacle).
      std::string text = std::to_string(ob.id);
      if (ob.type != core::ObstacleType::car) text.append(" ").append(core::to_string(ob.type));
      draw_text(cr, v.px(c0.x()) + 4, v.py(c0.y()) - 4, text, label);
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
    set_colour(cr, colours::ego, 0.85);
    cr->fill_preserve();
    cr->set_source_rgb(0.55, 0.05, 0.05);
    cr->set_line_width(1.2);
    cr->stroke();
    const Vec2 tip = box.center + box.heading() * (ego.length_m * 0.9);
    cr->move_to(v.px(box.center.x()), v.py(box.center.y()));
    cr->line_to(v.px(tip.x()), v.py(tip.y()));
    cr->stroke();
  }

  // Title with the legend, and a scale bar.
  char title[320];
  std::snprintf(title, sizeof title,
                "%s  (%s)  step %d, t = %.2f s   red: ego start · blue: obstacle (dark grey: static) · green: goal · "
                "brown dashed: route",
                sc.benchmark_id.c_str(), sc.version.c_str(), o.step, o.step * sc.dt);
  cr->set_source_rgb(0, 0, 0);
  draw_text(cr, 8, 19, title, 13);
  draw_scale_bar(cr, 10.0, v.height() - 12.0, v.scale(), std::min(150.0, 0.3 * v.width()));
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
  const View view = View::fit(xmin, ymin, xmax, ymax, o.max_width_px, o.max_height_px, 5.0, kTitlePx);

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

}  // namespace uap::viz
