// CommonRoad XML reader (2017a, 2018a, 2018b, 2020a): one pugixml parse, one pass over the
// top-level elements, references resolved at the end. Version differences are normalised here
// (see docs/COMMONROAD_FORMAT.md): seconds become steps, old obstacles get an initial state.
#include "uap_scenario/io.hpp"

#include <pugixml.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <utility>

namespace uap::scenario {
namespace {

constexpr std::string_view kWhitespace = " \t\r\n";

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(kWhitespace);
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(kWhitespace);
  return s.substr(b, e - b + 1);
}

bool is(const pugi::xml_node& n, std::string_view name) { return name == n.name(); }

// Speed-limit traffic signs whose additionalValue is the limit in m/s (as commonroad-io writes it).
bool is_speed_limit_sign(std::string_view id) { return id == "274" || id == "R2-1"; }

// A reference to check once the whole file is read (refs may point forward).
struct PendingRef {
  pugi::xml_node where;
  const char* what;
  int ref;
};

class Reader {
 public:
  // `xml` is parsed in place when `file` is given (the reader owns the buffer then); messages
  // take line numbers from the unmodified text, which is the file read again (errors only).
  Reader(std::string& xml, std::string name, std::optional<std::filesystem::path> file)
      : xml_(xml), name_(std::move(name)), file_(std::move(file)) {}

  Scenario read() {
    const std::size_t size = xml_.size();
    const pugi::xml_parse_result res =
        file_ ? doc_.load_buffer_inplace(xml_.data(), size, pugi::parse_default, pugi::encoding_utf8)
              : doc_.load_buffer(xml_.data(), size, pugi::parse_default, pugi::encoding_utf8);
    if (res.status == pugi::status_no_document_element) {
      // Plain text, an empty file or a bare XML declaration: nothing was cut short, so no "truncated?".
      throw ScenarioError(name_ + (size == 0 ? ": the file is empty" : ": no XML element in the file (plain text?)") +
                          ": not a CommonRoad file, which is XML with a <commonRoad> root");
    }
    if (!res) {
      const bool at_end = res.offset >= static_cast<std::ptrdiff_t>(size) - 1;
      throw ScenarioError(name_ + ": line " + std::to_string(line_of(res.offset)) + ": malformed XML: " +
                          res.description() + (at_end && size > 0 ? " (the file ends early: truncated?)" : ""));
    }
    const pugi::xml_node root = doc_.document_element();
    if (!is(root, "commonRoad")) {
      fail(root, std::string("root element is <") + root.name() + ">, expected <commonRoad>");
    }
    read_root_attributes(root);
    alias_large_lanelet_ids(root);
    for (const pugi::xml_node& el : root.children()) {
      if (el.type() != pugi::node_element) continue;
      const std::string_view n = el.name();
      if (n == "lanelet") {
        read_lanelet(el);
      } else if (n == "obstacle") {
        read_obstacle(el, std::nullopt);
      } else if (n == "dynamicObstacle") {
        read_obstacle(el, ObstacleRole::dynamic_obstacle);
      } else if (n == "staticObstacle") {
        read_obstacle(el, ObstacleRole::static_obstacle);
      } else if (n == "environmentObstacle") {
        read_obstacle(el, ObstacleRole::environment_obstacle);
      } else if (n == "phantomObstacle") {
        read_obstacle(el, ObstacleRole::phantom_obstacle);
      } else if (n == "planningProblem") {
        read_planning_problem(el);
      } else if (n == "trafficSign") {
        read_traffic_sign(el);
      } else if (n == "scenarioTags") {
        for (const pugi::xml_node& t : el.children()) {
          if (t.type() == pugi::node_element) add_tag(t.name());
        }
      }
      // Everything else (location, trafficLight, intersection, comments, non-schema elements of
      // commonroad-io fixtures) carries nothing the product uses: skipped on purpose.
    }
    // Every command needs the road: a file without one is not a scenario the product can use.
    if (sc_.lanelets.empty()) fail(root, "no <lanelet>: the road network is empty (a scenario needs at least one lanelet)");
    resolve();
    // Writer order (and the 2020a schema's): static, dynamic, environment, phantom. Sorting here
    // makes read -> write -> read give the same model for files that interleave them.
    std::stable_sort(sc_.obstacles.begin(), sc_.obstacles.end(),
                     [](const Obstacle& a, const Obstacle& b) { return rank(a.role) < rank(b.role); });
    return std::move(sc_);
  }

 private:
  static int rank(ObstacleRole r) {
    switch (r) {
      case ObstacleRole::static_obstacle: return 0;
      case ObstacleRole::dynamic_obstacle: return 1;
      case ObstacleRole::environment_obstacle: return 2;
      case ObstacleRole::phantom_obstacle: return 3;
    }
    return 4;
  }

  // ---- messages ------------------------------------------------------------------------------

  const std::string& original() const {
    if (!file_) return xml_;
    if (original_.empty()) {
      std::ifstream in(*file_, std::ios::binary);
      original_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    return original_;
  }

  int line_of(std::ptrdiff_t offset) const {
    const std::string& text = original();
    if (offset < 0) return 0;
    const auto end = text.begin() + std::min<std::ptrdiff_t>(offset, static_cast<std::ptrdiff_t>(text.size()));
    return 1 + static_cast<int>(std::count(text.begin(), end, '\n'));
  }

  std::string where(const pugi::xml_node& node) const {
    // The owner is the top-level element (lanelet 12, dynamicObstacle 5, ...); then the path
    // inside it, each part with its line.
    std::vector<pugi::xml_node> chain;
    for (pugi::xml_node n = node; n && n.type() == pugi::node_element; n = n.parent()) chain.push_back(n);
    std::reverse(chain.begin(), chain.end());  // chain[0] = commonRoad
    std::string out;
    if (chain.size() <= 1) {
      out = std::string(node.name()) + " (line " + std::to_string(line_of(node.offset_debug())) + ")";
      return out;
    }
    const pugi::xml_node owner = chain[1];
    out = owner.name();
    if (const pugi::xml_attribute id = owner.attribute("id")) out += std::string(" ") + id.value();
    out += " (line " + std::to_string(line_of(owner.offset_debug())) + ")";
    if (chain.size() > 2) {
      std::string path;
      for (std::size_t i = 2; i < chain.size(); ++i) {
        if (!path.empty()) path += '/';
        path += chain[i].name();
      }
      out += ": " + path + " (line " + std::to_string(line_of(node.offset_debug())) + ")";
    }
    return out;
  }

  [[noreturn]] void fail(const pugi::xml_node& node, const std::string& problem) const {
    throw ScenarioError(name_ + ": " + where(node) + ": " + problem);
  }

  // ---- scalars -------------------------------------------------------------------------------

  double number(const pugi::xml_node& el, std::string_view text) const {
    std::string_view t = trim(text);
    if (t.empty()) fail(el, "empty number");
    std::string_view digits = t;
    if (digits.front() == '+') digits.remove_prefix(1);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (ec == std::errc::result_out_of_range) fail(el, "'" + std::string(t) + "' is not a finite number");
    if (ec != std::errc() || ptr != digits.data() + digits.size()) {
      fail(el, "'" + std::string(t) + "' is not a number");
    }
    if (!std::isfinite(v)) fail(el, "'" + std::string(t) + "' is not a finite number");
    return v;
  }
  double number(const pugi::xml_node& el) const { return number(el, el.child_value()); }

  int integer(const pugi::xml_node& el, std::string_view text, const char* what) const {
    const std::string_view t = trim(text);
    int v = 0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc() || ptr != t.data() + t.size()) {
      fail(el, std::string(what) + " '" + std::string(t) + "' is not an integer");
    }
    return v;
  }

  int id_of(const pugi::xml_node& el) const {
    const pugi::xml_attribute a = el.attribute("id");
    if (!a) fail(el, "missing attribute id");
    return integer(el, a.value(), "id");
  }
  int ref_of(const pugi::xml_node& el) const {
    const pugi::xml_attribute a = el.attribute("ref");
    if (!a) fail(el, "missing attribute ref");
    return integer(el, a.value(), "ref");
  }

  std::optional<std::int64_t> wide(std::string_view text) const {
    const std::string_view t = trim(text);
    std::int64_t v = 0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc() || ptr != t.data() + t.size()) return std::nullopt;
    return v;
  }

  // Lanelet ids and refs: ids beyond int (a converted map uses 10-digit ids) get their alias.
  int lanelet_id(const pugi::xml_node& el, const char* attribute) const {
    const pugi::xml_attribute a = el.attribute(attribute);
    if (!a) fail(el, std::string("missing attribute ") + attribute);
    if (const auto w = wide(a.value())) {
      if (const auto it = aliases_.find(*w); it != aliases_.end()) return it->second;
    }
    return integer(el, a.value(), attribute);
  }

  std::int64_t sign_id(const pugi::xml_node& el, const char* attribute) const {
    const pugi::xml_attribute a = el.attribute(attribute);
    if (!a) fail(el, std::string("missing attribute ") + attribute);
    const auto w = wide(a.value());
    if (!w) fail(el, std::string(attribute) + " '" + a.value() + "' is not an integer");
    return *w;
  }

  void alias_large_lanelet_ids(const pugi::xml_node& root) {
    std::set<std::int64_t> large;
    for (const pugi::xml_node& el : root.children("lanelet")) {
      const auto w = wide(el.attribute("id").value());
      if (w && (*w > std::numeric_limits<int>::max() || *w < 0)) large.insert(*w);
    }
    int next = -1;
    for (const std::int64_t id : large) {
      aliases_[id] = next;
      sc_.lanelet_file_ids[next] = id;
      --next;
    }
  }

  pugi::xml_node required(const pugi::xml_node& parent, const char* name) const {
    const pugi::xml_node c = parent.child(name);
    if (!c) fail(parent, std::string("missing <") + name + ">");
    return c;
  }

  Vec2 point(const pugi::xml_node& p) const {
    // One pass over the children (this runs for every bound point and state). z of 3-D points is
    // ignored on purpose (the product is planar).
    pugi::xml_node x;
    pugi::xml_node y;
    for (pugi::xml_node c = p.first_child(); c; c = c.next_sibling()) {
      const char* n = c.name();
      if (n[0] == 'x' && n[1] == '\0') {
        x = c;
      } else if (n[0] == 'y' && n[1] == '\0') {
        y = c;
      }
    }
    if (!x) fail(p, "missing <x>");
    if (!y) fail(p, "missing <y>");
    return {number(x), number(y)};
  }

  // A value element: <exact> or <intervalStart>/<intervalEnd> (midpoint: the product's states
  // are deterministic).
  double value(const pugi::xml_node& el) const {
    const pugi::xml_node first = el.first_child();
    if (first && is(first, "exact")) return number(first);  // the common case, without a search
    if (const pugi::xml_node e = el.child("exact")) return number(e);
    const RealInterval iv = interval(el);
    return 0.5 * (iv.lo + iv.hi);
  }

  // An optional state variable written as NaN (NGSIM_Peachtree_12 has yawRate / slipAngle NaN)
  // means "not given": it stays absent. NaN anywhere else is an error.
  std::optional<double> optional_value(const pugi::xml_node& el) const {
    const pugi::xml_node e = el.child("exact");
    if (e) {
      std::string_view t = trim(e.child_value());
      if (t.size() == 3 && (t[0] == 'n' || t[0] == 'N') && (t[1] == 'a' || t[1] == 'A') &&
          (t[2] == 'n' || t[2] == 'N')) {
        return std::nullopt;
      }
    }
    return value(el);
  }

  RealInterval interval(const pugi::xml_node& el) const {
    if (const pugi::xml_node e = el.child("exact")) {
      const double v = number(e);
      return {v, v};
    }
    const pugi::xml_node s = el.child("intervalStart");
    const pugi::xml_node e = el.child("intervalEnd");
    if (!s || !e) fail(el, "needs <exact> or <intervalStart> and <intervalEnd>");
    RealInterval iv{number(s), number(e)};
    if (iv.lo > iv.hi) fail(el, "intervalStart is greater than intervalEnd");
    return iv;
  }

  // A time as read (seconds in 2017a/2018a, steps later) -> integer step.
  int step(const pugi::xml_node& el, double t) const {
    const double s = seconds_ ? std::round(t / sc_.dt) : t;
    if (!seconds_ && std::abs(t - std::round(t)) > 1e-9) {
      fail(el, "time step " + format(t) + " is not an integer");
    }
    if (std::abs(s) > static_cast<double>(std::numeric_limits<int>::max() / 2)) {
      fail(el, "time " + format(t) + " is out of range");
    }
    return static_cast<int>(std::round(s));
  }

  IntInterval time_interval(const pugi::xml_node& el) const {
    const RealInterval iv = interval(el);
    return {step(el, iv.lo), step(el, iv.hi)};
  }

  static std::string format(double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  }

  // ---- root ----------------------------------------------------------------------------------

  void read_root_attributes(const pugi::xml_node& root) {
    const pugi::xml_attribute version = root.attribute("commonRoadVersion");
    if (!version) fail(root, "missing attribute commonRoadVersion");
    sc_.version = version.value();
    if (sc_.version == "2017a" || sc_.version == "2018a") {
      seconds_ = true;
    } else if (sc_.version != "2018b" && sc_.version != "2020a") {
      fail(root, "unknown commonRoadVersion '" + sc_.version + "' (supported: 2017a, 2018a, 2018b, 2020a)");
    }
    const pugi::xml_attribute dt = root.attribute("timeStepSize");
    if (!dt) fail(root, "missing attribute timeStepSize");
    sc_.dt = number(root, dt.value());
    if (sc_.dt <= 0.0) fail(root, "timeStepSize " + std::string(dt.value()) + " is not positive");
    sc_.benchmark_id = root.attribute("benchmarkID").value();
    sc_.author = root.attribute("author").value();
    sc_.affiliation = root.attribute("affiliation").value();
    sc_.source = root.attribute("source").value();
    sc_.date = root.attribute("date").value();
    std::istringstream tags(root.attribute("tags").value());
    for (std::string t; tags >> t;) add_tag(t);
  }

  void add_tag(const std::string& t) {
    if (std::find(sc_.tags.begin(), sc_.tags.end(), t) == sc_.tags.end()) sc_.tags.push_back(t);
  }

  // ---- lanelets ------------------------------------------------------------------------------

  void read_bound(const pugi::xml_node& lanelet, const char* name, std::vector<Vec2>& pts,
                  std::string& marking) const {
    const pugi::xml_node b = required(lanelet, name);
    for (const pugi::xml_node& c : b.children()) {
      if (is(c, "point")) {
        pts.push_back(point(c));
      } else if (is(c, "lineMarking")) {
        marking = trim(c.child_value());
      }
    }
    if (pts.size() < 2) {
      fail(b, "has " + std::to_string(pts.size()) + (pts.size() == 1 ? " point" : " points") +
                  ", needs at least 2");
    }
  }

  Adjacency adjacency(const pugi::xml_node& el) {
    Adjacency a;
    a.ref = lanelet_id(el, "ref");
    const std::string_view dir = trim(el.attribute("drivingDir").value());
    if (dir == "same") {
      a.direction = DrivingDirection::same;
    } else if (dir == "opposite") {
      a.direction = DrivingDirection::opposite;
    } else {
      fail(el, "drivingDir '" + std::string(dir) + "' is neither 'same' nor 'opposite'");
    }
    refs_.push_back({el, el.name(), a.ref});
    return a;
  }

  void read_lanelet(const pugi::xml_node& el) {
    Lanelet l;
    l.id = lanelet_id(el, "id");
    read_bound(el, "leftBound", l.left_bound, l.left_marking);
    read_bound(el, "rightBound", l.right_bound, l.right_marking);
    for (const pugi::xml_node& c : el.children()) {
      if (c.type() != pugi::node_element) continue;
      const std::string_view n = c.name();
      if (n == "predecessor") {
        l.predecessors.push_back(lanelet_id(c, "ref"));
        refs_.push_back({c, "predecessor", l.predecessors.back()});
      } else if (n == "successor") {
        l.successors.push_back(lanelet_id(c, "ref"));
        refs_.push_back({c, "successor", l.successors.back()});
      } else if (n == "adjacentLeft") {
        l.adjacent_left = adjacency(c);
      } else if (n == "adjacentRight") {
        l.adjacent_right = adjacency(c);
      } else if (n == "laneletType") {
        l.types.emplace_back(trim(c.child_value()));
      } else if (n == "speedLimit") {
        const double v = c.child("exact") ? number(c.child("exact")) : number(c);
        if (v <= 0.0) fail(c, "speed limit " + format(v) + " is not positive");
        l.speed_limit_mps = v;
      } else if (n == "trafficSignRef") {
        sign_refs_.emplace_back(l.id, sign_id(c, "ref"));
      }
    }
    if (!sc_.lanelets.emplace(l.id, std::move(l)).second) fail(el, "duplicate lanelet id");
  }

  void read_traffic_sign(const pugi::xml_node& el) {
    // Only speed limits are used; any other sign is skipped on purpose.
    for (const pugi::xml_node& e : el.children("trafficSignElement")) {
      if (!is_speed_limit_sign(trim(e.child_value("trafficSignID")))) continue;
      const pugi::xml_node v = e.child("additionalValue");
      if (!v) continue;  // a speed-limit sign without a value limits nothing we can use
      const double mps = number(v);
      if (mps <= 0.0) fail(v, "speed limit " + format(mps) + " is not positive");
      const std::int64_t id = sign_id(el, "id");
      const auto it = speed_signs_.find(id);
      speed_signs_[id] = it == speed_signs_.end() ? mps : std::min(it->second, mps);
    }
  }

  // ---- shapes and states ---------------------------------------------------------------------

  Shape shape(const pugi::xml_node& s) const {
    const auto center = [&](const pugi::xml_node& parent) -> Vec2 {
      const pugi::xml_node c = parent.child("center");
      return c ? point(c) : Vec2::Zero();
    };
    if (is(s, "rectangle")) {
      Rectangle r;
      r.length = number(required(s, "length"));
      r.width = number(required(s, "width"));
      if (r.length <= 0.0 || r.width <= 0.0) fail(s, "length and width must be positive");
      if (const pugi::xml_node o = s.child("orientation")) r.orientation = number(o);
      r.center = center(s);
      return r;
    }
    if (is(s, "circle")) {
      Circle c;
      c.radius = number(required(s, "radius"));
      if (c.radius <= 0.0) fail(s, "radius must be positive");
      c.center = center(s);
      return c;
    }
    Polygon p;
    for (const pugi::xml_node& pt : s.children("point")) p.points.push_back(point(pt));
    if (p.points.size() < 3) fail(s, "has " + std::to_string(p.points.size()) + " points, needs at least 3");
    if (const auto crossing = crossing_edges(p.points)) {
      fail(s, "edges " + std::to_string(crossing->first + 1) + " and " + std::to_string(crossing->second + 1) +
                  " cross: the polygon intersects itself");
    }
    return p;
  }

  // Two edges of the closed outline that cross each other properly (touching and collinear overlaps
  // pass: real files repeat points), or nullopt. O(n^2): shapes have a handful of points.
  static std::optional<std::pair<std::size_t, std::size_t>> crossing_edges(const std::vector<Vec2>& pts) {
    std::size_t n = pts.size();
    if (n > 3 && pts.front() == pts.back()) --n;  // a closing point repeats the first
    const auto side = [](const Vec2& a, const Vec2& b, const Vec2& c) {
      const double cross = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
      return (cross > 0.0) - (cross < 0.0);
    };
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2& a = pts[i];
      const Vec2& b = pts[(i + 1) % n];
      for (std::size_t j = i + 2; j < n; ++j) {
        if (i == 0 && j == n - 1) continue;  // neighbours through the closing edge
        const Vec2& c = pts[j];
        const Vec2& d = pts[(j + 1) % n];
        const int s1 = side(a, b, c), s2 = side(a, b, d), s3 = side(c, d, a), s4 = side(c, d, b);
        if (s1 * s2 < 0 && s3 * s4 < 0) return std::make_pair(i, j);
      }
    }
    return std::nullopt;
  }

  static bool is_shape(const pugi::xml_node& n) {
    return is(n, "rectangle") || is(n, "circle") || is(n, "polygon");
  }

  std::vector<Shape> shapes(const pugi::xml_node& container) const {
    std::vector<Shape> out;
    for (const pugi::xml_node& c : container.children()) {
      if (c.type() == pugi::node_element && is_shape(c)) out.push_back(shape(c));
    }
    return out;
  }

  static Vec2 centre(const Shape& s) {
    if (const auto* r = std::get_if<Rectangle>(&s)) return r->center;
    if (const auto* c = std::get_if<Circle>(&s)) return c->center;
    const auto& p = std::get<Polygon>(s);
    Vec2 m = Vec2::Zero();
    for (const Vec2& v : p.points) m += v;
    return m / static_cast<double>(p.points.size());
  }

  // nullopt: a curvilinear state (commonroad-io's lateral-state fixtures give `distance` instead
  // of a position); it has no Cartesian meaning and is skipped on purpose.
  std::optional<ObstacleState> state(const pugi::xml_node& st, bool in_trajectory) const {
    ObstacleState s;
    pugi::xml_node pos;
    pugi::xml_node time;
    bool curvilinear = false;
    std::optional<double> yaw;
    std::optional<double> vx;
    std::optional<double> vy;
    for (pugi::xml_node c = st.first_child(); c; c = c.next_sibling()) {
      if (c.type() != pugi::node_element) continue;
      const std::string_view n = c.name();
      if (n == "position") {
        pos = c;
      } else if (n == "time") {
        time = c;
      } else if (n == "orientation") {
        yaw = value(c);
      } else if (n == "velocity") {
        vx = value(c);
      } else if (n == "velocityY") {
        vy = value(c);
      } else if (n == "acceleration") {
        s.acceleration = optional_value(c);
      } else if (n == "yawRate") {
        s.yaw_rate = optional_value(c);
      } else if (n == "slipAngle") {
        s.slip_angle = optional_value(c);
      } else if (n == "distance") {
        curvilinear = true;
      }
    }
    if (!pos) {
      if (in_trajectory && curvilinear) return std::nullopt;
      fail(st, "missing <position>");
    }
    if (!time) fail(st, "missing <time>");
    if (const pugi::xml_node p = pos.child("point")) {
      s.position = point(p);
    } else {
      const std::vector<Shape> sh = shapes(pos);
      if (sh.empty()) fail(pos, "needs a <point> or a shape");
      s.position = centre(sh.front());
    }
    s.time_step = step(time, value(time));
    if (vy) {
      // Point-mass state: velocity and velocityY are the x / y components.
      const double x = vx.value_or(0.0);
      s.velocity = std::hypot(x, *vy);
      s.orientation = yaw.value_or(std::atan2(*vy, x));
    } else {
      // Absent velocity / orientation (seen for static obstacles and fixtures) read as 0.
      s.velocity = vx.value_or(0.0);
      s.orientation = yaw.value_or(0.0);
    }
    return s;
  }

  // ---- obstacles -----------------------------------------------------------------------------

  void read_obstacle(const pugi::xml_node& el, std::optional<ObstacleRole> role) {
    Obstacle o;
    o.id = id_of(el);
    if (!role) {
      const pugi::xml_node r = required(el, "role");
      const std::string_view rv = trim(r.child_value());
      if (rv == "static") {
        role = ObstacleRole::static_obstacle;
      } else if (rv == "dynamic") {
        role = ObstacleRole::dynamic_obstacle;
      } else {
        fail(r, "role '" + std::string(rv) + "' is neither 'static' nor 'dynamic'");
      }
    }
    o.role = *role;
    const bool phantom = o.role == ObstacleRole::phantom_obstacle;
    if (const pugi::xml_node t = phantom ? el.child("type") : required(el, "type")) {
      const std::string_view tv = trim(t.child_value());
      const auto type = core::parse_obstacle_type(tv);
      if (!type) fail(t, "obstacle type '" + std::string(tv) + "' is not in the CommonRoad vocabulary");
      o.type = *type;
    }
    if (const pugi::xml_node s = phantom ? el.child("shape") : required(el, "shape")) {
      const std::vector<Shape> sh = shapes(s);
      if (sh.empty()) fail(s, "has no rectangle, circle or polygon");
      o.shape = sh.front();  // a shape group keeps its first member (none in the collected files)
    }
    if (const pugi::xml_node init = el.child("initialState")) o.initial_state = state(init, false);
    if (const pugi::xml_node traj = el.child("trajectory")) {
      o.trajectory.reserve(static_cast<std::size_t>(std::distance(traj.begin(), traj.end())));
      for (const pugi::xml_node& st : traj.children("state")) {
        std::optional<ObstacleState> s = state(st, true);
        if (!s) continue;
        if (!o.initial_state) {
          o.initial_state = s;  // 2017a / 2018a: the first trajectory state is the initial state
          continue;
        }
        // Some files repeat the initial step as the first trajectory state: keep initialState.
        if (s->time_step <= o.initial_state->time_step) continue;
        if (!o.trajectory.empty() && s->time_step <= o.trajectory.back().time_step) {
          fail(st, "time step " + std::to_string(s->time_step) + " does not follow time step " +
                       std::to_string(o.trajectory.back().time_step));
        }
        o.trajectory.push_back(*s);
      }
    }
    if (const pugi::xml_node occ = el.child("occupancySet")) {
      for (const pugi::xml_node& oc : occ.children("occupancy")) {
        Occupancy c;
        c.time = time_interval(required(oc, "time"));
        c.shapes = shapes(required(oc, "shape"));
        if (c.shapes.empty()) fail(oc.child("shape"), "has no rectangle, circle or polygon");
        o.occupancy_set.push_back(std::move(c));
      }
    }
    if (!o.initial_state && o.trajectory.empty() && o.occupancy_set.empty() &&
        (o.role == ObstacleRole::static_obstacle || o.role == ObstacleRole::dynamic_obstacle)) {
      // 2017a / 2018a static obstacles have no state: the shape's placement is the state.
      ObstacleState s;
      if (auto* r = std::get_if<Rectangle>(&o.shape)) {
        s.position = r->center;
        s.orientation = r->orientation;
        r->center = Vec2::Zero();
        r->orientation = 0.0;
      } else if (auto* c = std::get_if<Circle>(&o.shape)) {
        s.position = c->center;
        c->center = Vec2::Zero();
      }
      o.initial_state = s;
    }
    if (!obstacle_ids_.insert(o.id).second) fail(el, "duplicate obstacle id");
    sc_.obstacles.push_back(std::move(o));
  }

  // ---- planning problems ---------------------------------------------------------------------

  GoalState goal(const pugi::xml_node& g) {
    GoalState gs;
    gs.time_step = time_interval(required(g, "time"));
    if (const pugi::xml_node pos = g.child("position")) {
      GoalPosition p;
      for (const pugi::xml_node& c : pos.children()) {
        if (c.type() != pugi::node_element) continue;
        if (is(c, "lanelet")) {
          p.lanelets.push_back(lanelet_id(c, "ref"));
          refs_.push_back({c, "goal lanelet", p.lanelets.back()});
        } else if (is_shape(c)) {
          p.shapes.push_back(shape(c));
        } else if (is(c, "point")) {
          p.shapes.emplace_back(Circle{0.0, point(c)});
        }
      }
      if (p.empty()) fail(pos, "has no shape and no lanelet reference");
      gs.position = std::move(p);
    }
    if (const pugi::xml_node v = g.child("velocity")) gs.velocity = interval(v);
    if (const pugi::xml_node o = g.child("orientation")) gs.orientation = interval(o);
    return gs;
  }

  void read_planning_problem(const pugi::xml_node& el) {
    PlanningProblem pp;
    pp.id = id_of(el);
    pp.initial_state = *state(required(el, "initialState"), false);
    for (const pugi::xml_node& c : el.children()) {
      if (is(c, "goalState")) {
        pp.goals.push_back(goal(c));
      } else if (is(c, "goalRegion")) {  // 2017a
        for (const pugi::xml_node& s : c.children("state")) pp.goals.push_back(goal(s));
      }
    }
    // A problem without goal states occurs in a real file (ZAM_Zip-2_1_T-1): kept here, skipped by
    // the closed loop (nothing defines its success).
    if (!problem_ids_.insert(pp.id).second) fail(el, "duplicate planningProblem id");
    sc_.planning_problems.push_back(std::move(pp));
  }

  // ---- references ----------------------------------------------------------------------------

  void resolve() {
    for (const PendingRef& r : refs_) {
      if (!sc_.lanelets.contains(r.ref)) {
        fail(r.where, std::string(r.what) + " ref " + std::to_string(r.ref) + " names no lanelet");
      }
    }
    // A trafficSignRef to a sign that is not a speed limit (or is missing: signs are not used
    // otherwise) sets nothing.
    for (const auto& [lanelet, sign] : sign_refs_) {
      const auto it = speed_signs_.find(sign);
      if (it == speed_signs_.end()) continue;
      auto& limit = sc_.lanelets.at(lanelet).speed_limit_mps;
      limit = limit ? std::min(*limit, it->second) : it->second;
    }
  }

  std::string& xml_;
  std::string name_;
  std::optional<std::filesystem::path> file_;
  mutable std::string original_;
  pugi::xml_document doc_;
  Scenario sc_;
  bool seconds_ = false;
  std::vector<PendingRef> refs_;
  std::vector<std::pair<int, std::int64_t>> sign_refs_;
  std::map<std::int64_t, double> speed_signs_;
  std::set<int> obstacle_ids_;
  std::set<int> problem_ids_;
  std::map<std::int64_t, int> aliases_;
};

}  // namespace

Scenario read_scenario_string(const std::string& xml, const std::string& name) {
  // load_buffer copies: the caller's string is not modified.
  return Reader(const_cast<std::string&>(xml), name, std::nullopt).read();
}

Scenario read_scenario(const std::filesystem::path& file) {
  std::error_code ec;
  // A folder opens as a stream whose size reads as huge: without this check, std::bad_alloc.
  if (std::filesystem::is_directory(file, ec)) {
    throw ScenarioError(file.string() + ": is a folder, not a CommonRoad file (give one .xml file)");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ScenarioError(file.string() + ": cannot open for reading");
  std::string xml;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw ScenarioError(file.string() + ": cannot read");
  if (size > kMaxScenarioBytes) {
    throw ScenarioError(file.string() + ": the file has " + std::to_string(size >> 20) + " MiB, more than the " +
                        std::to_string(kMaxScenarioBytes >> 20) + " MiB a CommonRoad scenario may have here");
  }
  xml.resize(static_cast<std::size_t>(size));
  in.seekg(0, std::ios::beg);
  in.read(xml.data(), size);
  if (!in) throw ScenarioError(file.string() + ": cannot read");
  return Reader(xml, file.string(), file).read();
}

}  // namespace uap::scenario
