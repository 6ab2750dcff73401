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
          set_colour(cr, colours::prediction, 0.10 + 0.25 * w);
          cr->fill();
        }
        set_colour(cr, colours::prediction, 0.4 + 0.5 * w);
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
      case core::CandidateTier::valid: set_colour(cr, colours::valid, 0.55); break;
      case core::CandidateTier::collision_check_failed: set_colour(cr, colours::collision_check_failed, 0.55); break;
      case core::CandidateTier::off_road: set_colour(cr, colours::off_road, 0.35); break;
      case core::CandidateTier::infeasible: set_colour(cr, colours::infeasible, 0.3); break;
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
  set_colour(cr, colours::chosen);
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
      set_colour(cr, ob.role == scenario::ObstacleRole::static_obstacle ? colours::static_obstacle : colours::obstacle);
      cr->fill_preserve();
      set_colour(cr, colours::obstacle_edge);
    } else {
      set_colour(cr, colours::unseen);
      cr->fill_preserve();
      cr->set_source_rgb(0.5, 0.5, 0.5);
    }
    cr->set_line_width(1.0);
    cr->stroke();
    if (res.outcome == sim::Outcome::collision && ob.id == res.collision_obstacle && rec.step == res.outcome_step) {
      polygon_path(cr, v, scenario::shape_polygon(ob.shape, st->position, st->orientation));
      set_colour(cr, colours::collision);
      cr->set_line_width(3.5);
      cr->stroke();
    }
  }
  if (rec.snapshot) draw_snapshot(cr, v, *rec.snapshot);
  // Driven path so far, then the ego.
  set_colour(cr, colours::ego);
  cr->set_line_width(1.5);
  for (std::size_t i = 0; i <= idx && i < res.driven.states.size(); ++i) {
    const auto& s = res.driven.states[i];
    if (i == 0) cr->move_to(v.px(s.x), v.py(s.y));
    else cr->line_to(v.px(s.x), v.py(s.y));
  }
  cr->stroke();
  const core::VehicleParameters veh;
  polygon_path(cr, v, core::footprint(rec.ego, veh.length_m, veh.width_m).polygon());
  set_colour(cr, colours::ego);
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
  draw_text(cr, 10, o.height_px - 12.0,
            "red: ego and its driven path · blue: perceived obstacle (dark grey: static) · light grey: not perceived · "
            "green: goal · yellow outline: the obstacle hit",
            12);
  if (rec.snapshot) {
    draw_text(cr, 10, o.height_px - 30.0,
              "candidates: teal valid · orange collision check failed · purple off road · grey infeasible · dashed "
              "emergency · black: chosen · light blue: predicted means and 2-sigma ellipses (every 0.5 s)",
              12);
  }
  draw_scale_bar(cr, o.width_px - 150.0, 30.0, v.scale(), 120.0);
  save_png(surface, file);
}

// The runs of a comparison, in the order given: distinguishable on white, and none of the colours
// that mean something else in these pictures (ego red, obstacle blue, goal green).
const std::vector<Rgb> kPalette{{0.0, 0.0, 0.0},    {0.42, 0.24, 0.60}, {0.65, 0.34, 0.16}, {0.97, 0.51, 0.75},
                                {0.50, 0.50, 0.00}, {0.00, 0.50, 0.50}, {0.85, 0.65, 0.00}, {0.55, 0.55, 0.55}};
// Dash patterns of a series drawn over an identical earlier one (the k-th such series).
const std::vector<std::vector<double>> kDashes{{8.0, 5.0}, {2.0, 4.0}, {10.0, 3.0, 2.0, 3.0}, {4.0, 4.0}};

Rgb colour(std::size_t i) { return kPalette[i % kPalette.size()]; }

}  // namespace

int identical_series(const std::vector<Series>& series, std::size_t k) {
  for (std::size_t j = 0; j < k && k < series.size(); ++j) {
    if (series[j].t == series[k].t && series[j].y == series[k].y) return static_cast<int>(j);
  }
  return -1;
}

namespace {

/// One panel: a framed plot of y over t per series (colour k of the palette, or `colours`), round
/// ticks and labels on both axes (time in s below), its title (with the unit) and a one-line
/// definition; a series identical to an earlier one is dashed so that both stay visible;
/// "not computed" when no series has a value >= 0.
void draw_multi_panel(const Ctx& cr, double x0, double y0, double w, double h, const std::string& title,
                      const std::string& definition, const std::vector<Series>& series, double t_max,
                      const std::vector<Rgb>& colours = {}) {
  cr->set_source_rgb(0, 0, 0);
  draw_text(cr, x0, y0 - 20, title, 13);
  cr->set_source_rgb(0.35, 0.35, 0.35);
  draw_text(cr, x0, y0 - 6, definition, 11);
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
  const std::vector<double> yt = round_ticks(0.0, any && ymax > 0 ? ymax * 1.05 : 1.0, 6);
  const double ytop = yt.size() > 1 ? yt.back() + (yt.back() < ymax ? yt[1] - yt[0] : 0.0) : 1.0;
  const std::vector<double> tt = round_ticks(0.0, std::max(t_max, 1e-9), 10);
  const double y_step = yt.size() > 1 ? yt[1] - yt[0] : 1.0, t_step = tt.size() > 1 ? tt[1] - tt[0] : 1.0;
  const auto px_of = [&](double t) { return x0 + w * t / std::max(t_max, 1e-9); };
  const auto py_of = [&](double y) { return y0 + h - h * y / ytop; };
  // Grid and tick labels.
  cr->set_line_width(0.5);
  for (const double y : yt) {
    cr->set_source_rgb(0.85, 0.85, 0.85);
    cr->move_to(x0, py_of(y));
    cr->line_to(x0 + w, py_of(y));
    cr->stroke();
    cr->set_source_rgb(0.3, 0.3, 0.3);
    const std::string l = tick_label(y, y_step);
    draw_text(cr, x0 - 8 - 6.5 * static_cast<double>(l.size()), py_of(y) + 4, l, 11);
  }
  for (const double t : tt) {
    cr->set_source_rgb(0.85, 0.85, 0.85);
    cr->move_to(px_of(t), y0);
    cr->line_to(px_of(t), y0 + h);
    cr->stroke();
    cr->set_source_rgb(0.3, 0.3, 0.3);
    const std::string l = tick_label(t, t_step);
    draw_text(cr, px_of(t) - 3.2 * static_cast<double>(l.size()), y0 + h + 14, l, 11);
  }
  draw_text(cr, x0 + 0.5 * w - 22, y0 + h + 30, "time [s]", 11);
  cr->set_source_rgb(0, 0, 0);
  cr->set_line_width(1.0);
  cr->rectangle(x0, y0, w, h);
  cr->stroke();
  if (!any) {
    cr->set_source_rgb(0.5, 0.5, 0.5);
    draw_text(cr, x0 + 0.5 * w - 60, y0 + 0.5 * h, "not computed", 14);
    return;
  }
  std::size_t dashed = 0;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Rgb c = k < colours.size() ? colours[k] : colour(k);
    set_colour(cr, c);
    cr->set_line_width(colours.empty() ? 1.6 : 1.8);
    if (identical_series(series, k) >= 0) cr->set_dash(kDashes[dashed++ % kDashes.size()], 0.0);
    bool first = true;
    for (std::size_t i = 0; i < series[k].t.size(); ++i) {
      if (series[k].y[i] < 0) {
        first = true;
        continue;
      }
      const double px = px_of(series[k].t[i]);
      const double py = py_of(series[k].y[i]);
      if (first) cr->move_to(px, py);
      else cr->line_to(px, py);
      first = false;
    }
    cr->stroke();
    cr->unset_dash();
  }
}

constexpr const char* kSpeedTitle = "speed [m/s]";
constexpr const char* kSpeedDefinition = "the ego's speed along its heading";
constexpr const char* kRiskTruthTitle = "risk, ground truth [-]";
constexpr const char* kRiskTruthDefinition =
    "the chosen trajectory's risk (collision probability x harm, summed over the obstacles) against the recorded futures";
constexpr const char* kRiskPredictionTitle = "risk, predicted [-]";
constexpr const char* kRiskPredictionDefinition =
    "the same trajectory's risk under the method's own prediction and risk model (what the planner saw)";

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
  const int W = 900, H = 800;
  auto surface = Cairo::ImageSurface::create(Cairo::Surface::Format::ARGB32, W, H);
  auto cr = Cairo::Context::create(surface);
  cr->set_source_rgb(1, 1, 1);
  cr->paint();
  cr->set_source_rgb(0, 0, 0);
  draw_text(cr, 20, 24, o.title + "  (outcome: " + std::string(to_string(res.outcome)) + ")", 14);
  const std::vector<Rgb> one{colours::ego};
  draw_multi_panel(cr, 70, 80, W - 100, 170, kSpeedTitle, kSpeedDefinition, {Series{t, speed}}, t_max, one);
  draw_multi_panel(cr, 70, 330, W - 100, 170, kRiskTruthTitle, kRiskTruthDefinition, {Series{t, risk_gt}}, t_max, one);
  draw_multi_panel(cr, 70, 580, W - 100, 170, kRiskPredictionTitle, kRiskPredictionDefinition, {Series{t, risk_pred}}, t_max, one);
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

// The earlier run whose driven trajectory equals run k's in every state, -1 when none does.
int identical_run(const std::vector<ComparedRun>& runs, std::size_t k) {
  std::vector<Series> xs(runs.size());
  for (std::size_t i = 0; i <= k; ++i) {
    for (const auto& s : runs[i].result.driven.states) {
      xs[i].t.push_back(s.x);
      xs[i].y.push_back(s.y);
    }
  }
  return identical_series(xs, k);
}

// One line per run from y = 44 down: its colour swatch (dashed like its lines when it repeats an
// earlier run) at x, then legend_entry, "identical to ..." where it repeats one, + suffix.
void draw_legend(const Ctx& cr, double x, const std::vector<ComparedRun>& runs, double dt, const std::string& suffix) {
  std::size_t dashed = 0;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const double y = 44 + 22.0 * static_cast<double>(k);
    set_colour(cr, colour(k));
    cr->set_line_width(3.0);
    const int same = identical_run(runs, k);
    if (same >= 0) cr->set_dash(kDashes[dashed++ % kDashes.size()], 0.0);
    cr->move_to(x, y - 7);
    cr->line_to(x + 24, y - 7);
    cr->stroke();
    cr->unset_dash();
    cr->set_source_rgb(0, 0, 0);
    const std::string note = same >= 0 ? "  (drove the same path as " + runs[static_cast<std::size_t>(same)].label + ")" : "";
    draw_text(cr, x + 32, y, legend_entry(runs[k], dt) + note + suffix, 12);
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
  const int H = 800 + legend_h;
  {
    auto surface = Cairo::ImageSurface::create(Cairo::Surface::Format::ARGB32, W, H);
    auto cr = Cairo::Context::create(surface);
    cr->set_source_rgb(1, 1, 1);
    cr->paint();
    cr->set_source_rgb(0, 0, 0);
    draw_text(cr, 20, 24, title, 14);
    draw_legend(cr, 24, runs, sc.dt, "");
    const double top = 30.0 + legend_h;
    draw_multi_panel(cr, 70, top + 40, W - 100, 170, kSpeedTitle, kSpeedDefinition, speed, t_max);
    draw_multi_panel(cr, 70, top + 290, W - 100, 170, kRiskTruthTitle, kRiskTruthDefinition, gt, t_max);
    draw_multi_panel(cr, 70, top + 540, W - 100, 170, kRiskPredictionTitle, kRiskPredictionDefinition, pred, t_max);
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
      set_colour(cr, colours::static_obstacle);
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
    set_colour(cr, colours::obstacle, 0.6);
    cr->fill();
  }
  std::size_t dashed = 0;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& states = runs[k].result.driven.states;
    set_colour(cr, colour(k));
    cr->set_line_width(2.2);
    if (identical_run(runs, k) >= 0) cr->set_dash(kDashes[dashed++ % kDashes.size()], 0.0);
    for (std::size_t i = 0; i < states.size(); ++i) {
      if (i == 0) cr->move_to(v.px(states[i].x), v.py(states[i].y));
      else cr->line_to(v.px(states[i].x), v.py(states[i].y));
    }
    cr->stroke();
    cr->unset_dash();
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
  set_colour(cr, colours::ego);
  cr->fill();
  cr->restore();
  cr->set_source_rgb(0, 0, 0);
  draw_text(cr, 10, 22, title, 14);
  draw_legend(cr, 14, runs, sc.dt, "  (path: dot = end, cross = collision)");
  draw_text(cr, 10, SH - 12.0,
            "red: ego start · blue: obstacles at the start (dark grey: static), grey lines: their recorded paths · green: goal",
            12);
  draw_scale_bar(cr, SW - 150.0, SH - 30.0, v.scale(), 120.0);
  save_png(surface, scene_png);
  return {timeseries_png, scene_png};
}

}  // namespace uap::viz
