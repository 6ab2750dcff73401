// Frames of a closed-loop run and its time-series plots, with cairomm.
#include "uap_viz/run_render.hpp"

#include "view.hpp"

#include "uap_core/occupancy.hpp"

#include <cairomm/context.h>
#include <cairomm/surface.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>
#include <stdexcept>
#include <unistd.h>

namespace uap::viz {
namespace {

// Predicted Gaussians (2-sigma ellipses every 5th step, member x mode), the candidates coloured by
// tier (valid green, collision check failed orange, off road purple, infeasible grey; emergency
// dashed) and the chosen trajectory (black).
void draw_snapshot(const Ctx& cr, const View& v, const sim::StepSnapshot& snap) {
  for (const auto& op : snap.predictions.obstacles) {
    for (int m = 0; m < op.members(); ++m) {
      for (int k = 0; k < op.modes(); ++k) {
        const double w = op.weight(m, k);
        for (int t = 4; t < op.steps(); t += 5) {
          const auto& g = op.at(m, k, t);
          const Eigen::SelfAdjointEigenSolver<core::Mat2> es(g.cov);
          if (es.info() != Eigen::Success) continue;
          const core::Vec2 ev = es.eigenvalues().cwiseMax(0.0).cwiseSqrt() * 2.0;
          const core::Vec2 axis = es.eigenvectors().col(1);
          cr->save();
          cr->translate(v.px(g.mean.x()), v.py(g.mean.y()));
          cr->rotate(-std::atan2(axis.y(), axis.x()));
          cr->scale(std::max(ev(1) * v.scale(), 1.0), std::max(ev(0) * v.scale(), 1.0));
          cr->arc(0, 0, 1.0, 0, 2 * std::numbers::pi);
          cr->restore();
          cr->set_source_rgba(0.95, 0.5, 0.05, 0.12 + 0.3 * w);
          cr->fill();
        }
        cr->set_source_rgba(0.9, 0.45, 0.0, 0.4 + 0.5 * w);
        cr->set_line_width(1.0);
        for (int t = 0; t < op.steps(); ++t) {
          const auto& g = op.at(m, k, t);
          if (t == 0) cr->move_to(v.px(g.mean.x()), v.py(g.mean.y()));
          else cr->line_to(v.px(g.mean.x()), v.py(g.mean.y()));
        }
        cr->stroke();
      }
    }
  }
  for (const auto& c : snap.plan.candidates) {
    switch (c.tier) {
      case core::CandidateTier::valid: cr->set_source_rgba(0.1, 0.65, 0.2, 0.55); break;
      case core::CandidateTier::collision_check_failed: cr->set_source_rgba(0.95, 0.55, 0.0, 0.55); break;
      case core::CandidateTier::off_road: cr->set_source_rgba(0.6, 0.2, 0.7, 0.35); break;
      case core::CandidateTier::infeasible: cr->set_source_rgba(0.55, 0.55, 0.55, 0.3); break;
    }
    if (c.emergency) {
      const std::vector<double> dash{4.0, 3.0};
      cr->set_dash(dash, 0.0);
    }
    cr->set_line_width(0.8);
    trajectory_path(cr, v, c.trajectory);
    cr->stroke();
    cr->unset_dash();
  }
  cr->set_source_rgb(0, 0, 0);
  cr->set_line_width(2.5);
  trajectory_path(cr, v, snap.plan.trajectory);
  cr->stroke();
}

void draw_frame(const scenario::Scenario& sc, const sim::SimulationResult& res, std::size_t idx,
                const RunRenderOptions& o, const std::filesystem::path& file) {
  const sim::StepRecord& rec = res.steps[idx];
  auto surface = Cairo::ImageSurface::create(Cairo::Surface::Format::ARGB32, o.width_px, o.height_px);
  auto cr = Cairo::Context::create(surface);
  cr->set_source_rgb(1, 1, 1);
  cr->paint();
  const View v = View::centred(rec.ego.x, rec.ego.y, std::min(o.width_px, o.height_px) / (2.0 * o.view_ahead_m), o.width_px, o.height_px);
  draw_road(cr, v, sc);
  const std::set<int> seen(rec.observed_ids.begin(), rec.observed_ids.end());
  const bool planned = idx + 1 < res.steps.size();  // the terminal step has no observation
  for (const auto& ob : sc.obstacles) {
    const auto st = ob.role == scenario::ObstacleRole::static_obstacle ? ob.initial_state : ob.state_at(rec.step);
    if (!st) continue;
    polygon_path(cr, v, scenario::shape_polygon(ob.shape, st->position, st->orientation));
    const bool observed = !planned || seen.count(ob.id) > 0;
    if (observed) {
      cr->set_source_rgb(0.16, 0.38, 0.75);
      cr->fill_preserve();
      cr->set_source_rgb(0.05, 0.15, 0.4);
    } else {
      cr->set_source_rgb(0.93, 0.93, 0.93);
      cr->fill_preserve();
      cr->set_source_rgb(0.5, 0.5, 0.5);
    }
    cr->set_line_width(1.0);
    cr->stroke();
    if (res.outcome == sim::Outcome::collision && ob.id == res.collision_obstacle && rec.step == res.outcome_step) {
      polygon_path(cr, v, scenario::shape_polygon(ob.shape, st->position, st->orientation));
      cr->set_source_rgb(0.9, 0.1, 0.1);
      cr->set_line_width(3.0);
      cr->stroke();
    }
  }
  if (rec.snapshot) draw_snapshot(cr, v, *rec.snapshot);
  // Driven path so far, then the ego.
  cr->set_source_rgb(0.85, 0.2, 0.2);
  cr->set_line_width(1.5);
  for (std::size_t i = 0; i <= idx && i < res.driven.states.size(); ++i) {
    const auto& s = res.driven.states[i];
    if (i == 0) cr->move_to(v.px(s.x), v.py(s.y));
    else cr->line_to(v.px(s.x), v.py(s.y));
  }
  cr->stroke();
  const core::VehicleParameters veh;
  polygon_path(cr, v, core::footprint(rec.ego, veh.length_m, veh.width_m).polygon());
  cr->set_source_rgb(0.85, 0.1, 0.1);
  cr->fill();
  cr->set_source_rgb(0, 0, 0);
  char buf[256];
  std::snprintf(buf, sizeof buf, "step %d  t = %.1f s  v = %.1f m/s  seen %d of %d", rec.step, rec.step * sc.dt,
                rec.ego.v, rec.observed, rec.present);
  draw_text(cr, 10, 22, o.title, 15);
  draw_text(cr, 10, 44, buf, 14);
  if (!planned) {
    std::snprintf(buf, sizeof buf, "outcome: %s", std::string(to_string(res.outcome)).c_str());
    draw_text(cr, 10, 66, buf, 14);
  }
  draw_text(cr, 10, o.height_px - 12.0, "red: ego · blue: perceived obstacle · light grey: not perceived · green: goal", 12);
  if (rec.snapshot) {
    draw_text(cr, 10, o.height_px - 30.0,
         "candidates: green valid · orange collision check failed · purple off road · grey infeasible · dashed emergency;"
         " black: chosen; orange ellipses: predicted 2-sigma",
         12);
  }
  save_png(surface, file);
}

// Distinguishable on white, in the order runs are given.
const std::vector<Rgb> kPalette{{0.12, 0.47, 0.71}, {0.89, 0.10, 0.11}, {0.20, 0.63, 0.17}, {1.00, 0.50, 0.00},
                                {0.42, 0.24, 0.60}, {0.65, 0.34, 0.16}, {0.97, 0.51, 0.75}, {0.40, 0.40, 0.40}};

Rgb colour(std::size_t i) { return kPalette[i % kPalette.size()]; }

struct Series {
  std::vector<double> t, y;  ///< y < 0: not computed at that step
};

// One panel: a framed plot of y over t per series (colour k of the palette, or `colours`), with
// its title, y maximum and t maximum; "not computed" when no series has a value >= 0.
void draw_multi_panel(const Ctx& cr, double x0, double y0, double w, double h, const std::string& title,
                      const std::vector<Series>& series, double t_max, const std::vector<Rgb>& colours = {}) {
  cr->set_source_rgb(0, 0, 0);
  cr->set_line_width(1.0);
  cr->rectangle(x0, y0, w, h);
  cr->stroke();
  draw_text(cr, x0, y0 - 6, title, 13);
  double ymax = 0.0;
  bool any = false;
  for (const Series& s : series) {
    for (const double v : s.y) {
      if (v >= 0) {
        any = true;
        ymax = std::max(ymax, v);
      }
    }
  }
  if (!any) {
    cr->set_source_rgb(0.5, 0.5, 0.5);
    draw_text(cr, x0 + 0.5 * w - 60, y0 + 0.5 * h, "not computed", 14);
    return;
  }
  ymax = ymax > 0 ? ymax * 1.1 : 1.0;
  cr->set_source_rgb(0.3, 0.3, 0.3);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", ymax);
  draw_text(cr, x0 - 45, y0 + 10, buf, 11);
  draw_text(cr, x0 - 15, y0 + h, "0", 11);
  std::snprintf(buf, sizeof buf, "%.1f s", t_max);
  draw_text(cr, x0 + w - 30, y0 + h + 14, buf, 11);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Rgb c = k < colours.size() ? colours[k] : colour(k);
    cr->set_source_rgb(c.r, c.g, c.b);
    cr->set_line_width(colours.empty() ? 1.6 : 1.8);
    bool first = true;
    for (std::size_t i = 0; i < series[k].t.size(); ++i) {
      if (series[k].y[i] < 0) {
        first = true;
        continue;
      }
      const double px = x0 + w * series[k].t[i] / std::max(t_max, 1e-9);
      const double py = y0 + h - h * series[k].y[i] / ymax;
      if (first) cr->move_to(px, py);
      else cr->line_to(px, py);
      first = false;
    }
    cr->stroke();
  }
}

void draw_panel(const Ctx& cr, double x0, double y0, double w, double h, const std::string& title,
                const std::vector<double>& t, const std::vector<double>& y, double t_max) {
  draw_multi_panel(cr, x0, y0, w, h, title, {Series{t, y}}, t_max, {Rgb{0.1, 0.3, 0.8}});
}

}  // namespace

std::vector<std::filesystem::path> render_run(const scenario::Scenario& sc, const sim::SimulationResult& res,
                                              const std::filesystem::path& dir, const RunRenderOptions& o) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> files;
  const int every = std::max(1, o.frame_every_steps);
  for (std::size_t i = 0; i < res.steps.size(); ++i) {
    if (i % static_cast<std::size_t>(every) != 0 && i + 1 != res.steps.size()) continue;
    char name[64];
    std::snprintf(name, sizeof name, "frame_%04d.png", res.steps[i].step);
    files.push_back(dir / name);
    draw_frame(sc, res, i, o, files.back());
  }
  std::vector<double> t, speed, risk_gt, risk_pred;
  for (const auto& s : res.steps) {
    t.push_back(s.step * sc.dt);
    speed.push_back(s.ego.v);
    risk_gt.push_back(s.risk_ground_truth);
    risk_pred.push_back(s.risk_prediction);
  }
  const double t_max = t.empty() ? 1.0 : t.back();
  const int W = 900, H = 760;
  auto surface = Cairo::ImageSurface::create(Cairo::Surface::Format::ARGB32, W, H);
  auto cr = Cairo::Context::create(surface);
  cr->set_source_rgb(1, 1, 1);
  cr->paint();
  cr->set_source_rgb(0, 0, 0);
  draw_text(cr, 20, 24, o.title + "  (outcome: " + std::string(to_string(res.outcome)) + ")", 14);
  draw_panel(cr, 70, 60, W - 100, 190, "speed [m/s]", t, speed, t_max);
  draw_panel(cr, 70, 300, W - 100, 190, "risk (ground truth)", t, risk_gt, t_max);
  draw_panel(cr, 70, 540, W - 100, 190, "risk (prediction)", t, risk_pred, t_max);
  files.push_back(dir / "timeseries.png");
  save_png(surface, files.back());
  return files;
}

namespace {

std::string legend_entry(const ComparedRun& r, double dt) {
  std::string s = r.label + ": " + std::string(to_string(r.result.outcome));
  char buf[64];
  std::snprintf(buf, sizeof buf, " at %.1f s, mean speed %.2f m/s", r.result.outcome_step * dt, r.result.mean_speed_mps);
  return s + buf;
}

// One line per run from y = 44 down: its colour swatch at x, then legend_entry + suffix.
void draw_legend(const Ctx& cr, double x, const std::vector<ComparedRun>& runs, double dt, const std::string& suffix) {
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const Rgb c = colour(k);
    const double y = 44 + 22.0 * static_cast<double>(k);
    cr->set_source_rgb(c.r, c.g, c.b);
    cr->rectangle(x, y - 10, 24, 6);
    cr->fill();
    cr->set_source_rgb(0, 0, 0);
    draw_text(cr, x + 32, y, legend_entry(runs[k], dt) + suffix, 12);
  }
}

}  // namespace

std::vector<std::filesystem::path> render_comparison(const scenario::Scenario& sc, const std::vector<ComparedRun>& runs,
                                                     const std::filesystem::path& timeseries_png,
                                                     const std::filesystem::path& scene_png, const std::string& title) {
  if (runs.empty()) throw std::runtime_error("render_comparison: no run to draw");
  for (const auto& f : {timeseries_png, scene_png}) {
    if (f.has_parent_path()) std::filesystem::create_directories(f.parent_path());
  }
  std::vector<Series> speed(runs.size()), gt(runs.size()), pred(runs.size());
  double t_max = 0.1;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    for (const auto& s : runs[k].result.steps) {
      const double t = s.step * sc.dt;
      t_max = std::max(t_max, t);
      for (Series* x : {&speed[k], &gt[k], &pred[k]}) x->t.push_back(t);
      speed[k].y.push_back(s.ego.v);
      gt[k].y.push_back(s.risk_ground_truth);
      pred[k].y.push_back(s.risk_prediction);
    }
  }
  const int W = 1000;
  const int legend_h = 22 * static_cast<int>(runs.size()) + 10;
  const int H = 720 + legend_h;
  {
    auto surface = Cairo::ImageSurface::create(Cairo::Surface::Format::ARGB32, W, H);
    auto cr = Cairo::Context::create(surface);
    cr->set_source_rgb(1, 1, 1);
    cr->paint();
    cr->set_source_rgb(0, 0, 0);
    draw_text(cr, 20, 24, title, 14);
    draw_legend(cr, 24, runs, sc.dt, "");
    const double top = 30.0 + legend_h;
    draw_multi_panel(cr, 70, top + 20, W - 100, 180, "speed [m/s]", speed, t_max);
    draw_multi_panel(cr, 70, top + 250, W - 100, 180, "risk (ground truth)", gt, t_max);
    draw_multi_panel(cr, 70, top + 480, W - 100, 180, "risk (prediction)", pred, t_max);
    save_png(surface, timeseries_png);
  }
  // The scene: fit every driven path (and the ego start) with a margin.
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const auto& r : runs) {
    for (const auto& s : r.result.driven.states) {
      xmin = std::min(xmin, s.x), xmax = std::max(xmax, s.x);
      ymin = std::min(ymin, s.y), ymax = std::max(ymax, s.y);
    }
  }
  if (xmin > xmax) throw std::runtime_error("render_comparison: the runs drove no state");
  const double margin = 25.0;
  xmin -= margin, xmax += margin, ymin -= margin, ymax += margin;
  const int SW = 1000, SH = 800;
  const double scale = std::min(SW / (xmax - xmin), (SH - 40.0 - legend_h) / (ymax - ymin));
  const View v = View::centred(0.5 * (xmin + xmax), 0.5 * (ymin + ymax), scale, SW, SH - legend_h);
  auto surface = Cairo::ImageSurface::create(Cairo::Surface::Format::ARGB32, SW, SH);
  auto cr = Cairo::Context::create(surface);
  cr->set_source_rgb(1, 1, 1);
  cr->paint();
  cr->save();
  cr->translate(0, legend_h);
  draw_road(cr, v, sc);
  // Obstacles: their recorded paths (grey) and where they start (outlined).
  for (const auto& ob : sc.obstacles) {
    if (!ob.initial_state) continue;
    if (ob.role == scenario::ObstacleRole::static_obstacle) {
      polygon_path(cr, v, scenario::shape_polygon(ob.shape, ob.initial_state->position, ob.initial_state->orientation));
      cr->set_source_rgb(0.35, 0.35, 0.35);
      cr->fill();
      continue;
    }
    bool first = true;
    for (int k = 0; k <= ob.last_step(); ++k) {
      const auto st = ob.state_at(k);
      if (!st) continue;
      if (first) cr->move_to(v.px(st->position.x()), v.py(st->position.y()));
      else cr->line_to(v.px(st->position.x()), v.py(st->position.y()));
      first = false;
    }
    cr->set_source_rgba(0.3, 0.3, 0.3, 0.5);
    cr->set_line_width(1.0);
    cr->stroke();
    polygon_path(cr, v, scenario::shape_polygon(ob.shape, ob.initial_state->position, ob.initial_state->orientation));
    cr->set_source_rgba(0.16, 0.38, 0.75, 0.6);
    cr->fill();
  }
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const Rgb c = colour(k);
    const auto& states = runs[k].result.driven.states;
    cr->set_source_rgb(c.r, c.g, c.b);
    cr->set_line_width(2.2);
    for (std::size_t i = 0; i < states.size(); ++i) {
      if (i == 0) cr->move_to(v.px(states[i].x), v.py(states[i].y));
      else cr->line_to(v.px(states[i].x), v.py(states[i].y));
    }
    cr->stroke();
    const auto& end = states.back();
    const double ex = v.px(end.x), ey = v.py(end.y);
    if (runs[k].result.outcome == sim::Outcome::collision) {
      cr->set_line_width(3.0);
      cr->move_to(ex - 7, ey - 7);
      cr->line_to(ex + 7, ey + 7);
      cr->move_to(ex - 7, ey + 7);
      cr->line_to(ex + 7, ey - 7);
      cr->stroke();
    } else {
      cr->arc(ex, ey, 5.0, 0, 2 * std::numbers::pi);
      cr->fill();
    }
  }
  const auto& start = runs.front().result.driven.states.front();
  const core::VehicleParameters veh;
  polygon_path(cr, v, core::footprint(start, veh.length_m, veh.width_m).polygon());
  cr->set_source_rgb(0.1, 0.1, 0.1);
  cr->fill();
  cr->restore();
  cr->set_source_rgb(0, 0, 0);
  draw_text(cr, 10, 22, title, 14);
  draw_legend(cr, 14, runs, sc.dt, "  (path: dot = end, cross = collision)");
  draw_text(cr, 10, SH - 12.0, "black: ego start · blue: obstacles at the start, grey: their recorded paths · green: goal", 12);
  save_png(surface, scene_png);
  return {timeseries_png, scene_png};
}

}  // namespace uap::viz
