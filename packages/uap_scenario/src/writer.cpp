// CommonRoad 2020a XML writer. Numbers are printed shortest-round-trip (std::to_chars), so
// read -> write -> read gives back the same doubles. Files are written atomically.
#include "uap_scenario/io.hpp"

#include "uap_core/atomic_file.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <cstdint>
#include <map>
#include <string_view>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace uap::scenario {
namespace {

bool is_xml_name(std::string_view s) {
  if (s.empty()) return false;
  const auto start = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || static_cast<unsigned char>(c) >= 0x80;
  };
  if (!start(s.front())) return false;
  return std::all_of(s.begin(), s.end(), [&](char c) {
    return start(c) || (c >= '0' && c <= '9') || c == '-' || c == '.';
  });
}

class Writer {
 public:
  explicit Writer(const Scenario& sc) : sc_(sc) { out_.reserve(1 << 20); }

  std::string write() {
    out_ += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<commonRoad";
    attr("timeStepSize", num(sc_.dt));
    attr("commonRoadVersion", "2020a");
    attr("author", sc_.author);
    attr("affiliation", sc_.affiliation);
    attr("source", sc_.source);
    attr("benchmarkID", sc_.benchmark_id);
    attr("date", sc_.date);
    out_ += ">\n";
    // The model keeps no location: write the placeholder values real 2020a files use.
    out_ += "  <location>\n    <geoNameId>-999</geoNameId>\n    <gpsLatitude>999</gpsLatitude>\n"
            "    <gpsLongitude>999</gpsLongitude>\n  </location>\n";
    out_ += "  <scenarioTags>";
    for (const std::string& t : sc_.tags) {
      if (!is_xml_name(t)) throw ScenarioError("scenario " + sc_.benchmark_id + ": tag '" + t + "' cannot be written as an XML element");
      out_ += '<';
      out_ += t;
      out_ += "/>";
    }
    out_ += "</scenarioTags>\n";
    assign_speed_signs();
    for (const auto& [id, l] : sc_.lanelets) lanelet(l);
    for (const auto& [mps, id] : speed_signs_) traffic_sign(id, mps);
    // 2020a order: static, dynamic, environment, phantom.
    for (const ObstacleRole role : {ObstacleRole::static_obstacle, ObstacleRole::dynamic_obstacle,
                                    ObstacleRole::environment_obstacle, ObstacleRole::phantom_obstacle}) {
      for (const Obstacle& o : sc_.obstacles) {
        if (o.role == role) obstacle(o);
      }
    }
    for (const PlanningProblem& pp : sc_.planning_problems) planning_problem(pp);
    out_ += "</commonRoad>\n";
    return std::move(out_);
  }

 private:
  static std::string num(double v) {
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    return {buf, res.ptr};
  }
  static std::string num(int v) { return std::to_string(v); }
  static std::string num(std::int64_t v) { return std::to_string(v); }
  // The id a lanelet has in the file (see Scenario::lanelet_file_ids).
  [[nodiscard]] std::string lanelet_id(int id) const {
    const auto it = sc_.lanelet_file_ids.find(id);
    return it == sc_.lanelet_file_ids.end() ? num(id) : num(it->second);
  }

  void escaped(std::string_view s) {
    for (const char c : s) {
      switch (c) {
        case '&': out_ += "&amp;"; break;
        case '<': out_ += "&lt;"; break;
        case '>': out_ += "&gt;"; break;
        case '"': out_ += "&quot;"; break;
        default: out_ += c;
      }
    }
  }
  void attr(const char* name, std::string_view v) {
    out_ += ' ';
    out_ += name;
    out_ += "=\"";
    escaped(v);
    out_ += '"';
  }
  void indent(int depth) { out_.append(static_cast<std::size_t>(2 * depth), ' '); }
  void open(int depth, const char* name) {
    indent(depth);
    out_ += '<';
    out_ += name;
    out_ += ">\n";
  }
  void close(int depth, const char* name) {
    indent(depth);
    out_ += "</";
    out_ += name;
    out_ += ">\n";
  }
  void leaf(int depth, const char* name, std::string_view text) {
    indent(depth);
    out_ += '<';
    out_ += name;
    out_ += '>';
    escaped(text);
    out_ += "</";
    out_ += name;
    out_ += ">\n";
  }
  void ref(int depth, const char* name, const std::string& id) {
    indent(depth);
    out_ += '<';
    out_ += name;
    out_ += " ref=\"" + id + "\"/>\n";
  }
  void point(int depth, const char* name, const Vec2& p) {
    indent(depth);
    out_ += '<';
    out_ += name;
    out_ += "><x>" + num(p.x()) + "</x><y>" + num(p.y()) + "</y></";
    out_ += name;
    out_ += ">\n";
  }
  void exact(int depth, const char* name, const std::string& v) {
    indent(depth);
    out_ += '<';
    out_ += name;
    out_ += "><exact>" + v + "</exact></";
    out_ += name;
    out_ += ">\n";
  }
  void interval(int depth, const char* name, const std::string& lo, const std::string& hi) {
    indent(depth);
    out_ += '<';
    out_ += name;
    out_ += "><intervalStart>" + lo + "</intervalStart><intervalEnd>" + hi + "</intervalEnd></";
    out_ += name;
    out_ += ">\n";
  }

  // 2020a has no speedLimit element: a limit becomes a virtual speed-limit sign, one per value.
  void assign_speed_signs() {
    std::int64_t next = 0;
    for (const auto& [id, l] : sc_.lanelets) next = std::max<std::int64_t>(next, id);
    for (const auto& [id, file_id] : sc_.lanelet_file_ids) next = std::max(next, file_id);
    for (const Obstacle& o : sc_.obstacles) next = std::max<std::int64_t>(next, o.id);
    for (const PlanningProblem& p : sc_.planning_problems) next = std::max<std::int64_t>(next, p.id);
    for (const auto& [id, l] : sc_.lanelets) {
      if (l.speed_limit_mps && !speed_signs_.contains(*l.speed_limit_mps)) {
        speed_signs_.emplace(*l.speed_limit_mps, ++next);
      }
    }
  }
  void traffic_sign(std::int64_t id, double mps) {
    // The US sign where the benchmark says USA, the German one (also used for Zamunda) elsewhere.
    const bool usa = sc_.benchmark_id.starts_with("USA") || sc_.benchmark_id.find("_USA") != std::string::npos;
    out_ += "  <trafficSign id=\"" + num(id) + "\">\n";
    open(2, "trafficSignElement");
    leaf(3, "trafficSignID", usa ? "R2-1" : "274");
    leaf(3, "additionalValue", num(mps));
    close(2, "trafficSignElement");
    leaf(2, "virtual", "true");
    out_ += "  </trafficSign>\n";
  }

  void bound(const char* name, const std::vector<Vec2>& pts, const std::string& marking) {
    open(2, name);
    for (const Vec2& p : pts) point(3, "point", p);
    if (!marking.empty()) leaf(3, "lineMarking", marking);
    close(2, name);
  }
  void adjacency(const char* name, const Adjacency& a) {
    out_ += "    <";
    out_ += name;
    out_ += " ref=\"" + lanelet_id(a.ref) + "\" drivingDir=\"" +
            (a.direction == DrivingDirection::same ? "same" : "opposite") + "\"/>\n";
  }
  void lanelet(const Lanelet& l) {
    if (l.left_bound.size() < 2 || l.right_bound.size() < 2) {
      throw ScenarioError("scenario " + sc_.benchmark_id + ": lanelet " + num(l.id) +
                          ": a bound has fewer than 2 points");
    }
    out_ += "  <lanelet id=\"" + lanelet_id(l.id) + "\">\n";
    bound("leftBound", l.left_bound, l.left_marking);
    bound("rightBound", l.right_bound, l.right_marking);
    for (const int p : l.predecessors) ref(2, "predecessor", lanelet_id(p));
    for (const int s : l.successors) ref(2, "successor", lanelet_id(s));
    if (l.adjacent_left) adjacency("adjacentLeft", *l.adjacent_left);
    if (l.adjacent_right) adjacency("adjacentRight", *l.adjacent_right);
    for (const std::string& t : l.types) leaf(2, "laneletType", t);
    if (l.speed_limit_mps) ref(2, "trafficSignRef", num(speed_signs_.at(*l.speed_limit_mps)));
    out_ += "  </lanelet>\n";
  }

  void shape(int depth, const Shape& s) {
    if (const auto* r = std::get_if<Rectangle>(&s)) {
      open(depth, "rectangle");
      leaf(depth + 1, "length", num(r->length));
      leaf(depth + 1, "width", num(r->width));
      leaf(depth + 1, "orientation", num(r->orientation));
      point(depth + 1, "center", r->center);
      close(depth, "rectangle");
    } else if (const auto* c = std::get_if<Circle>(&s)) {
      open(depth, "circle");
      leaf(depth + 1, "radius", num(c->radius));
      point(depth + 1, "center", c->center);
      close(depth, "circle");
    } else {
      open(depth, "polygon");
      for (const Vec2& p : std::get<Polygon>(s).points) point(depth + 1, "point", p);
      close(depth, "polygon");
    }
  }

  void state(int depth, const char* name, const ObstacleState& s) {
    open(depth, name);
    open(depth + 1, "position");
    point(depth + 2, "point", s.position);
    close(depth + 1, "position");
    exact(depth + 1, "orientation", num(s.orientation));
    exact(depth + 1, "time", num(s.time_step));
    exact(depth + 1, "velocity", num(s.velocity));
    if (s.acceleration) exact(depth + 1, "acceleration", num(*s.acceleration));
    if (s.yaw_rate) exact(depth + 1, "yawRate", num(*s.yaw_rate));
    if (s.slip_angle) exact(depth + 1, "slipAngle", num(*s.slip_angle));
    close(depth, name);
  }

  void time(int depth, const IntInterval& t) {
    if (t.lo == t.hi) {
      exact(depth, "time", num(t.lo));
    } else {
      interval(depth, "time", num(t.lo), num(t.hi));
    }
  }

  void obstacle(const Obstacle& o) {
    const char* tag = "dynamicObstacle";
    switch (o.role) {
      case ObstacleRole::dynamic_obstacle: tag = "dynamicObstacle"; break;
      case ObstacleRole::static_obstacle: tag = "staticObstacle"; break;
      case ObstacleRole::environment_obstacle: tag = "environmentObstacle"; break;
      case ObstacleRole::phantom_obstacle: tag = "phantomObstacle"; break;
    }
    const bool phantom = o.role == ObstacleRole::phantom_obstacle;
    const bool needs_state = o.role == ObstacleRole::static_obstacle ||
                             (o.role == ObstacleRole::dynamic_obstacle && !o.trajectory.empty());
    if (needs_state && !o.initial_state) {
      throw ScenarioError("scenario " + sc_.benchmark_id + ": obstacle " + num(o.id) +
                          " has no initial state (2020a requires one)");
    }
    out_ += "  <";
    out_ += tag;
    out_ += " id=\"" + num(o.id) + "\">\n";
    // A phantom obstacle is only its occupancy set in 2020a: type and shape are not written.
    if (!phantom) {
      leaf(2, "type", core::to_string(o.type));
      open(2, "shape");
      shape(3, o.shape);
      close(2, "shape");
    }
    if (o.initial_state && o.role != ObstacleRole::environment_obstacle && !phantom) {
      state(2, "initialState", *o.initial_state);
    }
    if (!o.trajectory.empty() && o.role == ObstacleRole::dynamic_obstacle) {
      open(2, "trajectory");
      for (const ObstacleState& s : o.trajectory) state(3, "state", s);
      close(2, "trajectory");
    }
    if (!o.occupancy_set.empty() && (o.role == ObstacleRole::dynamic_obstacle || phantom)) {
      open(2, "occupancySet");
      for (const Occupancy& c : o.occupancy_set) {
        open(3, "occupancy");
        open(4, "shape");
        for (const Shape& s : c.shapes) shape(5, s);
        close(4, "shape");
        time(4, c.time);
        close(3, "occupancy");
      }
      close(2, "occupancySet");
    }
    out_ += "  </";
    out_ += tag;
    out_ += ">\n";
  }

  void planning_problem(const PlanningProblem& pp) {
    out_ += "  <planningProblem id=\"" + num(pp.id) + "\">\n";
    state(2, "initialState", pp.initial_state);
    for (const GoalState& g : pp.goals) {
      open(2, "goalState");
      if (g.position) {
        open(3, "position");
        for (const Shape& s : g.position->shapes) shape(4, s);
        for (const int l : g.position->lanelets) ref(4, "lanelet", lanelet_id(l));
        close(3, "position");
      }
      // 2020a goals always give time as an interval.
      interval(3, "time", num(g.time_step.lo), num(g.time_step.hi));
      if (g.orientation) interval(3, "orientation", num(g.orientation->lo), num(g.orientation->hi));
      if (g.velocity) interval(3, "velocity", num(g.velocity->lo), num(g.velocity->hi));
      close(2, "goalState");
    }
    out_ += "  </planningProblem>\n";
  }

  const Scenario& sc_;
  std::string out_;
  std::map<double, std::int64_t> speed_signs_;
};

}  // namespace

std::string write_scenario_string(const Scenario& scenario) { return Writer(scenario).write(); }

void write_scenario(const Scenario& scenario, const std::filesystem::path& file) {
  // Serialise first: a model that cannot be written leaves no file at all.
  const std::string xml = write_scenario_string(scenario);
  try {
    core::write_file_atomically(file, xml);
  } catch (const std::runtime_error& e) {
    throw ScenarioError(e.what());
  }
}

}  // namespace uap::scenario
