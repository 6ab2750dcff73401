// CommonRoad solution files: write (string building, atomic) and read (pugixml).
#include "uap_generator/solution.hpp"

#include "uap_core/atomic_file.hpp"

#include <pugixml.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace uap::generator {
namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", std::abs(v) < 5e-7 ? 0.0 : v);
  return buf;
}
std::string num4(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4f", std::abs(v) < 5e-5 ? 0.0 : v);
  return buf;
}

double child_double(const pugi::xml_node& n, const char* name, const std::string& where) {
  const pugi::xml_node c = n.child(name);
  if (!c) throw SolutionError(where + ": <" + name + "> missing");
  const char* text = c.child_value();
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || !std::isfinite(v)) throw SolutionError(where + ": <" + name + "> is not a number: '" + text + "'");
  return v;
}

}  // namespace

std::string solution_benchmark_id(const Solution& s) {
  return "KS" + std::to_string(s.vehicle_type) + ":SM1:" + s.benchmark_id + ":2020a";
}

std::string write_solution_string(const Solution& s) {
  const core::VehicleParameters veh = core::commonroad_vehicle(s.vehicle_type);
  std::string out;
  out.reserve(256 + s.trajectory.states.size() * 220);
  out += "<?xml version='1.0' encoding='UTF-8'?>\n";
  std::string processor;
  for (const char ch : s.processor) {
    if (ch == '"') processor += "&quot;";
    else if (ch == '&') processor += "&amp;";
    else if (ch == '<') processor += "&lt;";
    else processor += ch;
  }
  out += "<CommonRoadSolution benchmark_id=\"" + solution_benchmark_id(s) + "\" computation_time=\"" +
         num(s.computation_time_s) + "\" processor_name=\"" + processor + "\">\n";
  out += "  <ksTrajectory planningProblem=\"" + std::to_string(s.planning_problem_id) + "\">\n";
  const double b = veh.rear_axle_m;
  for (std::size_t i = 0; i < s.trajectory.states.size(); ++i) {
    const core::State& st = s.trajectory.states[i];
    // The KS model's reference point is the rear axle; our states are the footprint centre.
    const double xr = st.x - b * std::cos(st.yaw);
    const double yr = st.y - b * std::sin(st.yaw);
    const double steer = std::atan(st.curvature * veh.wheelbase_m());
    out += "    <ksState>\n";
    out += "      <x>" + num4(xr) + "</x>\n";
    out += "      <y>" + num4(yr) + "</y>\n";
    out += "      <steeringAngle>" + num4(steer) + "</steeringAngle>\n";
    out += "      <velocity>" + num4(st.v) + "</velocity>\n";
    out += "      <orientation>" + num4(st.yaw) + "</orientation>\n";
    out += "      <time>" + std::to_string(s.first_step + static_cast<int>(i)) + "</time>\n";
    out += "    </ksState>\n";
  }
  out += "  </ksTrajectory>\n</CommonRoadSolution>\n";
  return out;
}

void write_solution(const Solution& solution, const std::filesystem::path& file) {
  try {
    core::write_file_atomically(file, write_solution_string(solution));
  } catch (const std::exception& e) {
    throw SolutionError(file.string() + ": cannot write solution: " + e.what());
  }
}

Solution read_solution_string(const std::string& xml, const std::string& name) {
  pugi::xml_document doc;
  const pugi::xml_parse_result r = doc.load_buffer(xml.data(), xml.size());
  if (!r) throw SolutionError(name + ": not XML: " + r.description());
  const pugi::xml_node root = doc.child("CommonRoadSolution");
  if (!root) throw SolutionError(name + ": root element is not <CommonRoadSolution>");
  Solution s;
  const std::string bid = root.attribute("benchmark_id").as_string();
  // "KS2:SM1:<id>:2020a"
  std::vector<std::string> parts;
  std::stringstream ss(bid);
  for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
  if (parts.size() == 4 && parts[0].size() == 3 && parts[0].rfind("KS", 0) == 0) {
    s.vehicle_type = parts[0][2] - '0';
    s.benchmark_id = parts[2];
  } else {
    s.benchmark_id = bid;
  }
  const pugi::xml_node traj = root.child("ksTrajectory");
  if (!traj) throw SolutionError(name + ": <ksTrajectory> missing (only KS solutions are supported)");
  s.planning_problem_id = traj.attribute("planningProblem").as_int(-1);
  core::VehicleParameters veh;
  try {
    veh = core::commonroad_vehicle(s.vehicle_type);
  } catch (const std::exception&) {
    throw SolutionError(name + ": unknown vehicle type in benchmark_id '" + bid + "'");
  }
  int line = 0;
  int prev_time = 0;
  for (const pugi::xml_node st : traj.children("ksState")) {
    const std::string where = name + ": ksState " + std::to_string(line);
    core::State c;
    const double xr = child_double(st, "x", where);
    const double yr = child_double(st, "y", where);
    c.yaw = child_double(st, "orientation", where);
    c.v = child_double(st, "velocity", where);
    const double steer = child_double(st, "steeringAngle", where);
    const int t = static_cast<int>(std::lround(child_double(st, "time", where)));
    c.x = xr + veh.rear_axle_m * std::cos(c.yaw);
    c.y = yr + veh.rear_axle_m * std::sin(c.yaw);
    c.curvature = std::tan(steer) / veh.wheelbase_m();
    if (line == 0) {
      s.first_step = t;
    } else if (t != prev_time + 1) {
      throw SolutionError(where + ": time " + std::to_string(t) + " does not follow " + std::to_string(prev_time));
    }
    c.t_s = t * s.dt_s;
    prev_time = t;
    s.trajectory.states.push_back(c);
    ++line;
  }
  if (s.trajectory.states.empty()) throw SolutionError(name + ": <ksTrajectory> has no <ksState>");
  // Accelerations from the speeds (the KS state has none).
  auto& v = s.trajectory.states;
  for (std::size_t i = 0; i + 1 < v.size(); ++i) v[i].a = (v[i + 1].v - v[i].v) / s.dt_s;
  if (v.size() >= 2) v.back().a = v[v.size() - 2].a;
  return s;
}

Solution read_solution(const std::filesystem::path& file) {
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (f == nullptr) throw SolutionError(file.string() + ": cannot open solution file");
  std::string data;
  char buf[65536];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) data.append(buf, n);
  std::fclose(f);
  return read_solution_string(data, file.string());
}

std::filesystem::path solution_path_for(const std::filesystem::path& scenario_file) {
  return scenario_file.parent_path() / (scenario_file.stem().string() + ".solution.xml");
}

bool is_solution_file(const std::filesystem::path& file) {
  const std::string n = file.filename().string();
  const std::string suffix = ".solution.xml";
  return n.size() >= suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace uap::generator
