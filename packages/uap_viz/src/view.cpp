// The shared view, paths, colours and road painter of uap_viz.
#include "view.hpp"

#include "uap_core/atomic_file.hpp"
#include "uap_core/occupancy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace uap::viz {

View View::fit(double xmin, double ymin, double xmax, double ymax, int max_w_px, int max_h_px, double margin_m,
               int title_px) {
  View v;
  v.x0_ = xmin - margin_m;
  v.y0_ = ymax + margin_m;
  v.origin_y_ = title_px;
  const double w = (xmax - xmin) + 2 * margin_m;
  const double h = (ymax - ymin) + 2 * margin_m;
  v.scale_ = std::clamp(std::min(max_w_px / w, max_h_px / h), 0.05, 40.0);
  v.width_ = std::max(64, static_cast<int>(std::ceil(w * v.scale_)));
  v.height_ = std::max(64, static_cast<int>(std::ceil(h * v.scale_))) + title_px;
  return v;
}

View View::centred(double cx, double cy, double scale, int w_px, int h_px) {
  View v;
  v.x0_ = cx;
  v.y0_ = cy;
  v.origin_x_ = 0.5 * w_px;
  v.origin_y_ = 0.5 * h_px;
  v.scale_ = scale;
  v.width_ = w_px;
  v.height_ = h_px;
  return v;
}

std::vector<double> round_ticks(double lo, double hi, int max_ticks) {
  max_ticks = std::max(max_ticks, 2);
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / (max_ticks - 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * mag;
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * mag >= raw * (1 - 1e-9)) {
      step = m * mag;
      break;
    }
  }
  std::vector<double> out;
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1.0) out.push_back(k * step + 0.0);
  return out;
}

std::string tick_label(double value, double step) {
  value = std::round(value / step) * step + 0.0;  // a multiple of the step, no "-0"
  char buf[32];
  if (step < 1e-3 || step >= 1e6) {
    std::snprintf(buf, sizeof buf, "%.3g", value);  // 5e-05, 0.00015
  } else {
    const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
    std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  }
  return buf;
}

double scale_bar_m(double px_per_m, double max_px) {
  double best = 0.01;
  for (double mag = 0.01; mag <= 1e6; mag *= 10.0) {
    for (const double m : {1.0, 2.0, 5.0}) {
      if (m * mag * px_per_m <= max_px) best = m * mag;
    }
  }
  return best;
}

void draw_scale_bar(const Ctx& cr, double x, double y, double px_per_m, double max_px) {
  const double m = scale_bar_m(px_per_m, max_px);
  const double len = m * px_per_m;
  cr->set_source_rgb(0, 0, 0);
  cr->set_line_width(3.0);
  cr->move_to(x, y);
  cr->line_to(x + len, y);
  cr->stroke();
  cr->set_line_width(1.0);
  for (const double e : {x, x + len}) {
    cr->move_to(e, y - 5);
    cr->line_to(e, y + 2);
  }
  cr->stroke();
  char buf[32];
  if (m >= 1.0) std::snprintf(buf, sizeof buf, "%.0f m", m);
  else std::snprintf(buf, sizeof buf, "%.2g m", m);
  draw_text(cr, x, y - 8, buf, 11);
}

void polygon_path(const Ctx& cr, const View& v, const core::Polygon2& p) {
  if (p.empty()) return;
  cr->move_to(v.px(p[0].x()), v.py(p[0].y()));
  for (std::size_t i = 1; i < p.size(); ++i) cr->line_to(v.px(p[i].x()), v.py(p[i].y()));
  cr->close_path();
}

void polyline_path(const Ctx& cr, const View& v, const std::vector<core::Vec2>& p) {
  if (p.empty()) return;
  cr->move_to(v.px(p[0].x()), v.py(p[0].y()));
  for (std::size_t i = 1; i < p.size(); ++i) cr->line_to(v.px(p[i].x()), v.py(p[i].y()));
}

void trajectory_path(const Ctx& cr, const View& v, const core::Trajectory& t) {
  for (std::size_t i = 0; i < t.states.size(); ++i) {
    if (i == 0) cr->move_to(v.px(t.states[i].x), v.py(t.states[i].y));
    else cr->line_to(v.px(t.states[i].x), v.py(t.states[i].y));
  }
}

void draw_text(const Ctx& cr, double x, double y, const std::string& s, double size) {
  cr->select_font_face("sans", Cairo::ToyFontFace::Slant::NORMAL, Cairo::ToyFontFace::Weight::NORMAL);
  cr->set_font_size(size);
  cr->move_to(x, y);
  cr->show_text(s);
}

namespace {

void bound_line(const Ctx& cr, const View& v, const std::vector<core::Vec2>& pts, const std::string& marking) {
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

}  // namespace

void draw_road(const Ctx& cr, const View& v, const scenario::Scenario& sc) {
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
  for (const auto& pp : sc.planning_problems) {
    for (const auto& g : pp.goals) {
      if (!g.position) continue;
      for (const auto& sh : g.position->shapes) {
        polygon_path(cr, v, scenario::shape_polygon(sh, core::Vec2::Zero(), 0.0));
      }
      for (int ref : g.position->lanelets) {
        const auto& l = sc.lanelet(ref);
        polygon_path(cr, v, core::lanelet_polygon(l.left_bound, l.right_bound));
      }
      set_colour(cr, colours::goal, 0.35);
      cr->fill_preserve();
      set_colour(cr, colours::goal_edge);
      cr->set_line_width(1.5);
      cr->stroke();
    }
  }
}

std::vector<core::Polygon2> obstacle_polygons(const scenario::Obstacle& o, int step) {
  std::vector<core::Polygon2> out;
  if (const auto st = o.state_at(step)) {
    out.push_back(scenario::shape_polygon(o.shape, st->position, st->orientation));
    return out;
  }
  for (const auto& occ : o.occupancy_set) {
    if (!occ.time.contains(step)) continue;
    for (const auto& sh : occ.shapes) out.push_back(scenario::shape_polygon(sh, core::Vec2::Zero(), 0.0));
  }
  return out;
}

void save_png(const Cairo::RefPtr<Cairo::ImageSurface>& surface, const std::filesystem::path& file) {
  try {
    core::write_file_atomically(file, [&](const std::filesystem::path& tmp) { surface->write_to_png(tmp.string()); });
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": cannot write PNG: " + e.what());
  }
}

}  // namespace uap::viz
