// Lanelet routing: Dijkstra over successors and same-direction lane changes, the route's centre
// line (lane changes blended over the lanelet), and the drivable area.
#include "uap_scenario/routing.hpp"

#include "planar.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <set>

namespace uap::scenario {
namespace {

double polyline_length(const std::vector<Vec2>& pts) {
  double s = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) s += (pts[i] - pts[i - 1]).norm();
  return s;
}

double heading_at(const std::vector<Vec2>& line, const Vec2& p) {
  std::size_t best = 1;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < line.size(); ++i) {
    const double d = detail::distance_to_polyline({line[i - 1], line[i]}, p);
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  const Vec2 d = line[best] - line[best - 1];
  return std::atan2(d.y(), d.x());
}

// Per-call view of the lanelet graph: centre lines and lengths computed once.
struct Graph {
  Graph(const Scenario& sc, const RoutingOptions& opt) : scenario(sc) {
    for (const auto& [id, l] : sc.lanelets) {
      Node n;
      n.center = l.center_line();
      n.length = polyline_length(n.center);
      nodes.emplace(id, std::move(n));
    }
    // Same-direction neighbours, symmetric: some maps give the adjacency on one side only.
    for (const auto& [id, l] : sc.lanelets) {
      for (const auto* adj : {&l.adjacent_left, &l.adjacent_right}) {
        if (!*adj || (*adj)->direction != DrivingDirection::same || !nodes.contains((*adj)->ref)) continue;
        add_neighbour(id, (*adj)->ref);
        add_neighbour((*adj)->ref, id);
      }
    }
    if (opt.shared_bound_tolerance_m > 0.0) infer_neighbours(opt.shared_bound_tolerance_m);
  }
  void infer_neighbours(double tol) {
    const auto near = [tol](const Vec2& a, const Vec2& b) { return (a - b).norm() <= tol; };
    for (const auto& [a, la] : scenario.lanelets) {
      if (la.adjacent_right) continue;
      for (const auto& [b, lb] : scenario.lanelets) {
        if (a == b || lb.adjacent_left) continue;
        if (near(la.right_bound.front(), lb.left_bound.front()) && near(la.right_bound.back(), lb.left_bound.back())) {
          add_neighbour(a, b);
          add_neighbour(b, a);
        }
      }
    }
  }
  void add_neighbour(int a, int b) {
    auto& v = nodes.at(a).neighbours;
    if (a != b && std::find(v.begin(), v.end(), b) == v.end()) v.push_back(b);
  }
  [[nodiscard]] bool lateral(int a, int b) const {
    const auto& v = nodes.at(a).neighbours;
    return std::find(v.begin(), v.end(), b) != v.end();
  }

  struct Node {
    std::vector<Vec2> center;
    double length = 0.0;
    std::vector<int> neighbours;
  };
  const Scenario& scenario;
  std::map<int, Node> nodes;
};

std::vector<int> start_lanelets(const Scenario& sc, const Graph& g, const ObstacleState& s,
                                const RoutingOptions& opt) {
  std::vector<int> starts = lanelets_at(sc, s.position);
  if (starts.empty()) {
    double best = opt.start_snap_radius_m;
    for (const auto& [id, l] : sc.lanelets) {
      const double d = std::min(detail::distance_to_polyline(l.left_bound, s.position),
                                detail::distance_to_polyline(l.right_bound, s.position));
      if (d <= best) {
        best = d;
        starts = {id};
      }
    }
  }
  // Prefer lanelets that run the way the vehicle heads (overlaps at junctions).
  std::vector<int> aligned;
  for (const int id : starts) {
    const auto& c = g.nodes.at(id).center;
    if (c.size() >= 2 && std::cos(heading_at(c, s.position) - s.orientation) > 0.0) aligned.push_back(id);
  }
  return aligned.empty() ? starts : aligned;
}

// Dijkstra: following a successor costs the current lanelet's length, a lane change the penalty.
// Returns the lanelet sequence to the nearest target, empty when none is reachable.
std::vector<int> shortest(const Graph& g, const std::vector<int>& starts, const std::set<int>& targets,
                          const RoutingOptions& opt) {
  std::map<int, double> dist;
  std::map<int, int> prev;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (const int s : starts) {
    dist[s] = 0.0;
    open.emplace(0.0, s);
  }
  while (!open.empty()) {
    const auto [d, u] = open.top();
    open.pop();
    if (d > dist.at(u)) continue;
    if (targets.contains(u)) {
      std::vector<int> path{u};
      for (auto it = prev.find(u); it != prev.end(); it = prev.find(it->second)) path.push_back(it->second);
      std::reverse(path.begin(), path.end());
      return path;
    }
    const auto relax = [&](int v, double cost) {
      if (!g.nodes.contains(v)) return;
      const double nd = d + cost;
      const auto it = dist.find(v);
      if (it == dist.end() || nd < it->second) {
        dist[v] = nd;
        prev[v] = u;
        open.emplace(nd, v);
      }
    };
    const Graph::Node& n = g.nodes.at(u);
    for (const int s : g.scenario.lanelet(u).successors) relax(s, n.length);
    for (const int v : n.neighbours) relax(v, opt.lane_change_penalty_m);
  }
  return {};
}

// Time-only goal: the longest chain of successors (no lane changes), searched depth-first within
// a budget; cycles (roundabouts) are cut by never revisiting a lanelet on the current chain.
std::vector<int> longest_chain(const Graph& g, const std::vector<int>& starts, const RoutingOptions& opt) {
  std::vector<int> best;
  double best_len = -1.0;
  int budget = opt.max_chain_expansions;
  std::vector<int> chain;
  std::set<int> on_chain;
  const std::function<void(int, double)> dfs = [&](int u, double len) {
    chain.push_back(u);
    on_chain.insert(u);
    const double total = len + g.nodes.at(u).length;
    bool extended = false;
    if (total < opt.max_chain_length_m) {
      for (const int s : g.scenario.lanelet(u).successors) {
        if (budget <= 0) break;
        if (on_chain.contains(s) || !g.nodes.contains(s)) continue;
        --budget;
        extended = true;
        dfs(s, total);
      }
    }
    if (!extended && total > best_len) {
      best_len = total;
      best = chain;
    }
    on_chain.erase(u);
    chain.pop_back();
  };
  for (const int s : starts) dfs(s, 0.0);
  return best;
}

std::vector<Vec2> blend(const std::vector<Vec2>& from, const std::vector<Vec2>& to) {
  const std::size_t n = std::max<std::size_t>({from.size(), to.size(), 20});
  const std::vector<Vec2> a = core::resample_polyline(from, n);
  const std::vector<Vec2> b = core::resample_polyline(to, n);
  std::vector<Vec2> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double u = static_cast<double>(k) / static_cast<double>(n - 1);
    const double w = u * u * (3.0 - 2.0 * u);  // smoothstep: no heading jump at either end
    out[k] = (1.0 - w) * a[k] + w * b[k];
  }
  return out;
}

void append(std::vector<Vec2>& line, const std::vector<Vec2>& part) {
  for (const Vec2& p : part) {
    if (line.empty() || (p - line.back()).norm() > 1e-6) line.push_back(p);
  }
}

// The lanelets before each lane change replaced by their neighbours in the target lane, back as far
// as the target lane's predecessors are neighbours of the route's lanelets.
std::vector<int> early_lane_changes(const Graph& g, std::vector<int> seq) {
  for (int i = static_cast<int>(seq.size()) - 2; i >= 0; --i) {
    if (!g.lateral(seq[i], seq[i + 1])) continue;
    std::vector<int> moved;  // replacements for seq[j], j = i-1 down to `stop`
    int cur = seq[i + 1];
    int j = i - 1;
    for (; j >= 0; --j) {
      int found = -1;
      for (const auto& [id, l] : g.scenario.lanelets) {
        const bool pred = std::find(l.successors.begin(), l.successors.end(), cur) != l.successors.end();
        if (pred && (id == seq[j] || g.lateral(seq[j], id))) {
          found = id;
          break;
        }
      }
      if (found < 0) break;
      moved.push_back(found);
      cur = found;
    }
    // seq[0..j] stay, then the change seq[j] -> moved.back() (when j >= 0), then the target lane.
    std::vector<int> out(seq.begin(), seq.begin() + (j + 1));
    out.insert(out.end(), moved.rbegin(), moved.rend());
    out.insert(out.end(), seq.begin() + i + 1, seq.end());
    seq = std::move(out);
    i = std::min<int>(i, static_cast<int>(seq.size()) - 1);
  }
  return seq;
}

// Successors past the last lanelet (the straightest continuation) for at least `length_m`.
void extend_beyond(const Graph& g, std::vector<int>& seq, double length_m) {
  double extra = 0.0;
  std::set<int> on(seq.begin(), seq.end());
  while (extra < length_m && !seq.empty()) {
    const auto& last = g.nodes.at(seq.back()).center;
    if (last.size() < 2) break;
    const double h_end = std::atan2((last.back() - last[last.size() - 2]).y(), (last.back() - last[last.size() - 2]).x());
    int best = -1;
    double best_turn = 1e9;
    for (const int s : g.scenario.lanelet(seq.back()).successors) {
      if (!g.nodes.contains(s) || on.contains(s)) continue;
      const auto& c = g.nodes.at(s).center;
      if (c.size() < 2) continue;
      const Vec2 d = c.back() - c.front();
      const double turn = std::abs(std::remainder(std::atan2(d.y(), d.x()) - h_end, 2.0 * std::numbers::pi));
      if (turn < best_turn) {
        best_turn = turn;
        best = s;
      }
    }
    if (best < 0) break;
    seq.push_back(best);
    on.insert(best);
    extra += g.nodes.at(best).length;
  }
}

Route make_route(const Graph& g, std::vector<int> lanelets) {
  Route r;
  r.lanelets = std::move(lanelets);
  const auto& ids = r.lanelets;
  for (std::size_t i = 0; i < ids.size();) {
    // A run of lane changes i -> ... -> j shares one stretch of road: blend over it.
    std::size_t j = i;
    while (j + 1 < ids.size() && g.lateral(ids[j], ids[j + 1])) ++j;
    const auto& from = g.nodes.at(ids[i]).center;
    if (j == i) {
      append(r.center_line, from);
    } else {
      append(r.center_line, blend(from, g.nodes.at(ids[j]).center));
    }
    i = j + 1;
  }
  r.length_m = polyline_length(r.center_line);
  return r;
}

}  // namespace

std::vector<int> lanelets_at(const Scenario& scenario, const Vec2& point) {
  std::vector<int> out;
  for (const auto& [id, l] : scenario.lanelets) {
    if (detail::bounding_box(l).contains(point, 1e-9) && detail::point_in_lanelet(l, point)) out.push_back(id);
  }
  return out;
}

std::vector<int> goal_lanelets(const Scenario& scenario, const GoalState& goal) {
  std::set<int> out;
  if (!goal.position) return {};
  for (const int id : goal.position->lanelets) out.insert(id);
  for (const Shape& s : goal.position->shapes) {
    const core::Polygon2 poly = shape_polygon(s, Vec2::Zero(), 0.0);
    Vec2 c = Vec2::Zero();
    if (const auto* r = std::get_if<Rectangle>(&s)) {
      c = r->center;
    } else if (const auto* ci = std::get_if<Circle>(&s)) {
      c = ci->center;
    } else {
      for (const Vec2& p : poly) c += p;
      c /= static_cast<double>(std::max<std::size_t>(poly.size(), 1));
    }
    std::vector<int> at = lanelets_at(scenario, c);
    if (at.empty()) {
      const detail::Box box = detail::bounding_box(poly);
      for (const auto& [id, l] : scenario.lanelets) {
        if (detail::bounding_box(l).overlaps(box) && detail::rings_overlap(detail::lanelet_ring(l), poly)) {
          at.push_back(id);
        }
      }
    }
    out.insert(at.begin(), at.end());
  }
  return {out.begin(), out.end()};
}

std::optional<Route> find_route(const Scenario& scenario, const PlanningProblem& problem) {
  return find_route(scenario, problem, RoutingOptions{});
}

std::optional<Route> find_route(const Scenario& scenario, const PlanningProblem& problem,
                                const RoutingOptions& options) {
  if (scenario.lanelets.empty()) return std::nullopt;
  const Graph g(scenario, options);
  const std::vector<int> starts = start_lanelets(scenario, g, problem.initial_state, options);
  if (starts.empty()) return std::nullopt;
  std::set<int> targets;
  // No goal state at all (a real file has one such problem): drive along the road as for time-only.
  bool time_only = problem.goals.empty();
  for (const GoalState& goal : problem.goals) {
    if (!goal.position) {
      time_only = true;
      continue;
    }
    for (const int id : goal_lanelets(scenario, goal)) targets.insert(id);
  }
  if (!targets.empty()) {
    std::vector<int> path = shortest(g, starts, targets, options);
    if (!path.empty()) {
      if (options.early_lane_change) path = early_lane_changes(g, std::move(path));
      extend_beyond(g, path, options.extend_beyond_goal_m);
      return make_route(g, std::move(path));
    }
  }
  if (time_only) {
    std::vector<int> path = longest_chain(g, starts, options);
    if (!path.empty()) return make_route(g, std::move(path));
  }
  return std::nullopt;
}

core::ReferencePath reference_path(const Route& route) { return core::ReferencePath(route.center_line); }

namespace {

/// `bound` moved by `offset` along its left normal (negative: to the right), point by point.
std::vector<Vec2> shifted(const std::vector<Vec2>& bound, double offset) {
  std::vector<Vec2> out = bound;
  const std::size_t n = bound.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 t = bound[std::min(i + 1, n - 1)] - bound[i > 0 ? i - 1 : 0];
    const double len = t.norm();
    if (len > 1e-9) out[i] += offset * Vec2(-t.y(), t.x()) / len;
  }
  return out;
}

/// The first (at_end = false) or last point of `bound` moved by `length` away from the bound.
void lengthened(std::vector<Vec2>& bound, bool at_end, double length) {
  const std::size_t n = bound.size();
  const Vec2 a = at_end ? bound[n - 2] : bound[1];
  Vec2& p = at_end ? bound[n - 1] : bound[0];
  const Vec2 d = p - a;
  if (d.norm() > 1e-9) p += length * d / d.norm();
}

}  // namespace

core::DrivableArea drivable_area(const Scenario& scenario, const core::OrientedBox* start) {
  std::vector<core::Polygon2> polys;
  polys.reserve(scenario.lanelets.size());
  const double e = kLaneletSeamTolerance_m;
  const core::Polygon2 start_polygon = start != nullptr ? start->polygon() : core::Polygon2{};
  for (const auto& [id, l] : scenario.lanelets) {
    if (l.left_bound.size() < 2 || l.right_bound.size() < 2) {
      polys.push_back(core::lanelet_polygon(l.left_bound, l.right_bound));  // throws, naming the problem
      continue;
    }
    if (start != nullptr && l.predecessors.empty()) {
      // The apron: the entry edge extruded backwards along the bounds' first directions (each
      // bound's first point moved back by the footprint's length, then joined to the edge).
      std::vector<Vec2> apron_left{l.left_bound[0], l.left_bound[1]}, apron_right{l.right_bound[0], l.right_bound[1]};
      lengthened(apron_left, false, start->length);
      lengthened(apron_right, false, start->length);
      apron_left[1] = l.left_bound[0];
      apron_right[1] = l.right_bound[0];
      if (apron_left[0] != apron_left[1] && apron_right[0] != apron_right[1]) {
        core::Polygon2 apron = core::lanelet_polygon(apron_left, apron_right);
        if (core::polygons_intersect(apron, start_polygon)) polys.push_back(std::move(apron));
      }
    }
    std::vector<Vec2> left = l.adjacent_left ? shifted(l.left_bound, e) : l.left_bound;
    std::vector<Vec2> right = l.adjacent_right ? shifted(l.right_bound, -e) : l.right_bound;
    for (const bool at_end : {false, true}) {
      if (at_end ? l.successors.empty() : l.predecessors.empty()) continue;
      lengthened(left, at_end, e);
      lengthened(right, at_end, e);
    }
    polys.push_back(core::lanelet_polygon(left, right));
  }
  return core::DrivableArea(polys);
}

}  // namespace uap::scenario
