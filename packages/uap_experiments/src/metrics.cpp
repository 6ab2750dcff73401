// Summaries of per-scenario results and their CSV / JSON / Markdown forms.
#include "uap_experiments/metrics.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace uap::experiments {
namespace {

std::string fmt(double v, const char* f = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) {
    if (c == '"') q += '"';
    q += (c == '\n' ? ' ' : c);
  }
  return q + "\"";
}

std::vector<std::string> parse_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

// Rows written before planning problems and failure causes were recorded have the first 18 fields.
const char* kResultHeaderV1 =
    "scenario,file,method,planner,perception,outcome,outcome_step,collision_obstacle,time_to_goal_s,"
    "mean_speed_mps,steps,plan_ms_mean,plan_ms_max,mean_abs_jerk_mps3,mean_abs_steering_rate_radps,fallback_steps,"
    "fallback_reasons,error";
const char* kResultHeader =
    "scenario,file,method,planner,perception,outcome,outcome_step,collision_obstacle,time_to_goal_s,"
    "mean_speed_mps,steps,plan_ms_mean,plan_ms_max,mean_abs_jerk_mps3,mean_abs_steering_rate_radps,fallback_steps,"
    "fallback_reasons,error,planning_problem,failure_cause,goal_distance_m,goal_failed,note";
const char* kStepHeader = "scenario,method,planner,perception,step,plan_ms";

double to_d(const std::string& s, const std::string& where) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) throw std::runtime_error(where + ": not a number: '" + s + "'");
  return v;
}
int to_i(const std::string& s, const std::string& where) { return static_cast<int>(std::lround(to_d(s, where))); }

std::vector<std::string> read_lines(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) {
    if (!l.empty()) lines.push_back(l);
  }
  return lines;
}

}  // namespace

void wilson_interval(int k, int n, double& lo, double& hi) {
  if (n <= 0) {
    lo = 0.0;
    hi = 1.0;
    return;
  }
  const double z = 1.959963984540054;
  const double p = static_cast<double>(k) / n;
  const double den = 1.0 + z * z / n;
  const double centre = (p + z * z / (2.0 * n)) / den;
  const double half = z * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / den;
  lo = std::max(0.0, centre - half);
  hi = std::min(1.0, centre + half);
}

std::string encode_counts(const std::map<std::string, int>& counts) {
  std::string out;
  for (const auto& [what, n] : counts) {
    if (!out.empty()) out += ';';
    out += what;
    out += ':';
    out += std::to_string(n);
  }
  return out;
}

void add_counts(const std::string& encoded, std::map<std::string, int>& counts) {
  std::stringstream in(encoded);
  for (std::string item; std::getline(in, item, ';');) {
    const auto colon = item.rfind(':');
    if (colon != std::string::npos) counts[item.substr(0, colon)] += std::stoi(item.substr(colon + 1));
  }
}

std::vector<Summary> summarize(const std::vector<ScenarioResult>& results, const std::vector<StepTime>& steps) {
  std::vector<Summary> out;
  std::map<std::tuple<std::string, std::string, std::string>, std::size_t> index;
  auto group = [&](const std::string& m, const std::string& p, const std::string& q) -> Summary& {
    const auto key = std::make_tuple(m, p, q);
    auto it = index.find(key);
    if (it == index.end()) {
      Summary s;
      s.method = m;
      s.planner = p;
      s.perception = q;
      out.push_back(s);
      it = index.emplace(key, out.size() - 1).first;
    }
    return out[it->second];
  };
  std::map<std::size_t, double> speed_sum, ttg_sum, jerk_sum, steer_sum;
  std::map<std::size_t, int> ttg_n, planned, fallbacks;
  std::map<std::size_t, std::map<std::string, int>> reasons, causes;
  for (const auto& r : results) {
    Summary& s = group(r.method, r.planner, r.perception);
    const std::size_t gi = index.at(std::make_tuple(r.method, r.planner, r.perception));
    if (r.outcome == "error") {
      ++s.errors;
      continue;
    }
    if (r.outcome == "skipped") {
      ++s.skipped;
      continue;
    }
    ++s.n;
    if (r.outcome == "success") ++s.success;
    else if (r.outcome == "late") ++s.late;
    else if (r.outcome == "collision") ++s.collision;
    else if (r.outcome == "off_road") ++s.off_road;
    else ++s.timeout;
    speed_sum[gi] += r.mean_speed_mps;
    jerk_sum[gi] += r.mean_abs_jerk_mps3;
    steer_sum[gi] += r.mean_abs_steering_rate_radps;
    planned[gi] += r.steps;
    fallbacks[gi] += r.fallback_steps;
    add_counts(r.fallback_reasons, reasons[gi]);
    if (r.outcome != "success") ++causes[gi][r.failure_cause.empty() ? r.outcome : r.failure_cause];
    if (r.outcome == "success" || r.outcome == "late") {
      ttg_sum[gi] += r.time_to_goal_s;
      ++ttg_n[gi];
    }
  }
  std::map<std::size_t, std::vector<double>> times;
  for (const auto& st : steps) {
    const auto key = std::make_tuple(st.method, st.planner, st.perception);
    const auto it = index.find(key);
    if (it != index.end()) times[it->second].push_back(st.plan_ms);
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    Summary& s = out[i];
    const double n = s.n > 0 ? s.n : 1;
    s.sr = s.success / n;
    s.sr_incl_late = (s.success + s.late) / n;
    s.cr = (s.collision + s.off_road) / n;
    s.collision_rate = s.collision / n;
    s.off_road_rate = s.off_road / n;
    s.timeout_rate = s.timeout / n;
    s.as_mps = speed_sum[i] / n;
    s.mean_time_to_goal_s = ttg_n[i] > 0 ? ttg_sum[i] / ttg_n[i] : 0.0;
    s.mean_abs_jerk_mps3 = jerk_sum[i] / n;
    s.mean_abs_steering_rate_radps = steer_sum[i] / n;
    s.fallback_rate = planned[i] > 0 ? static_cast<double>(fallbacks[i]) / planned[i] : 0.0;
    s.fallback_reasons = encode_counts(reasons[i]);
    s.failure_causes = encode_counts(causes[i]);
    wilson_interval(s.success, s.n, s.sr_ci95_lo, s.sr_ci95_hi);
    wilson_interval(s.collision + s.off_road, s.n, s.cr_ci95_lo, s.cr_ci95_hi);
    auto& t = times[i];
    if (!t.empty()) {
      double sum = 0.0;
      for (const double v : t) sum += v;
      s.plan_ms_mean = sum / static_cast<double>(t.size());
      std::sort(t.begin(), t.end());
      const auto rank = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(t.size())));
      s.plan_ms_p99 = t[std::max<std::size_t>(rank, 1) - 1];
    }
  }
  return out;
}

void sort_results(std::vector<ScenarioResult>& r) {
  std::stable_sort(r.begin(), r.end(), [](const ScenarioResult& a, const ScenarioResult& b) {
    return std::tie(a.method, a.planner, a.perception, a.file, a.planning_problem) <
           std::tie(b.method, b.planner, b.perception, b.file, b.planning_problem);
  });
}

void sort_steps(std::vector<StepTime>& s) {
  std::stable_sort(s.begin(), s.end(), [](const StepTime& a, const StepTime& b) {
    return std::tie(a.method, a.planner, a.perception, a.scenario, a.step) <
           std::tie(b.method, b.planner, b.perception, b.scenario, b.step);
  });
}

void write_results_csv(std::ostream& out, const std::vector<ScenarioResult>& results) {
  out << kResultHeader << "\n";
  for (const auto& r : results) {
    out << csv_field(r.scenario) << ',' << csv_field(r.file) << ',' << csv_field(r.method) << ','
        << csv_field(r.planner) << ',' << csv_field(r.perception) << ',' << r.outcome << ',' << r.outcome_step << ','
        << r.collision_obstacle << ',' << fmt(r.time_to_goal_s) << ',' << fmt(r.mean_speed_mps) << ',' << r.steps
        << ',' << fmt(r.plan_ms_mean, "%.4f") << ',' << fmt(r.plan_ms_max, "%.4f") << ',' << fmt(r.mean_abs_jerk_mps3)
        << ',' << fmt(r.mean_abs_steering_rate_radps) << ',' << r.fallback_steps << ',' << csv_field(r.fallback_reasons)
        << ',' << csv_field(r.error) << ',' << r.planning_problem << ',' << csv_field(r.failure_cause) << ','
        << fmt(r.goal_distance_m) << ',' << csv_field(r.goal_failed) << ',' << csv_field(r.note) << "\n";
  }
}

void write_steps_csv(std::ostream& out, const std::vector<StepTime>& steps) {
  out << kStepHeader << "\n";
  for (const auto& s : steps) {
    out << csv_field(s.scenario) << ',' << csv_field(s.method) << ',' << csv_field(s.planner) << ','
        << csv_field(s.perception) << ',' << s.step << ',' << fmt(s.plan_ms, "%.4f") << "\n";
  }
}

std::vector<ScenarioResult> read_results_csv(const std::filesystem::path& file) {
  const auto lines = read_lines(file);
  if (lines.empty() || (lines[0] != kResultHeader && lines[0] != kResultHeaderV1)) {
    throw std::runtime_error(file.string() + ": line 1: not a results.csv header");
  }
  const std::size_t fields = lines[0] == kResultHeader ? 23 : 18;
  std::vector<ScenarioResult> out;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::string where = file.string() + ": line " + std::to_string(i + 1);
    const auto f = parse_csv_line(lines[i]);
    if (f.size() != fields) {
      throw std::runtime_error(where + ": expected " + std::to_string(fields) + " fields, got " + std::to_string(f.size()));
    }
    ScenarioResult r;
    r.scenario = f[0];
    r.file = f[1];
    r.method = f[2];
    r.planner = f[3];
    r.perception = f[4];
    r.outcome = f[5];
    r.outcome_step = to_i(f[6], where);
    r.collision_obstacle = to_i(f[7], where);
    r.time_to_goal_s = to_d(f[8], where);
    r.mean_speed_mps = to_d(f[9], where);
    r.steps = to_i(f[10], where);
    r.plan_ms_mean = to_d(f[11], where);
    r.plan_ms_max = to_d(f[12], where);
    r.mean_abs_jerk_mps3 = to_d(f[13], where);
    r.mean_abs_steering_rate_radps = to_d(f[14], where);
    r.fallback_steps = to_i(f[15], where);
    r.fallback_reasons = f[16];
    r.error = f[17];
    if (fields == 23) {
      r.planning_problem = to_i(f[18], where);
      r.failure_cause = f[19];
      r.goal_distance_m = to_d(f[20], where);
      r.goal_failed = f[21];
      r.note = f[22];
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<StepTime> read_steps_csv(const std::filesystem::path& file) {
  const auto lines = read_lines(file);
  if (lines.empty() || lines[0] != kStepHeader) throw std::runtime_error(file.string() + ": line 1: not a steps.csv header");
  std::vector<StepTime> out;
  out.reserve(lines.size());
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::string where = file.string() + ": line " + std::to_string(i + 1);
    const auto f = parse_csv_line(lines[i]);
    if (f.size() != 6) throw std::runtime_error(where + ": expected 6 fields, got " + std::to_string(f.size()));
    out.push_back({f[0], f[1], f[2], f[3], to_i(f[4], where), to_d(f[5], where)});
  }
  return out;
}

nlohmann::json summary_json(const std::vector<Summary>& summaries) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& s : summaries) {
    rows.push_back({{"method", s.method},
                    {"planner", s.planner},
                    {"perception", s.perception},
                    {"n", s.n},
                    {"errors", s.errors},
                    {"skipped", s.skipped},
                    {"success", s.success},
                    {"late", s.late},
                    {"collision", s.collision},
                    {"off_road", s.off_road},
                    {"timeout", s.timeout},
                    {"sr", s.sr},
                    {"sr_incl_late", s.sr_incl_late},
                    {"cr", s.cr},
                    {"collision_rate", s.collision_rate},
                    {"off_road_rate", s.off_road_rate},
                    {"timeout_rate", s.timeout_rate},
                    {"as_mps", s.as_mps},
                    {"sr_ci95", {s.sr_ci95_lo, s.sr_ci95_hi}},
                    {"cr_ci95", {s.cr_ci95_lo, s.cr_ci95_hi}},
                    {"mean_time_to_goal_s", s.mean_time_to_goal_s},
                    {"plan_ms_mean", s.plan_ms_mean},
                    {"plan_ms_p99", s.plan_ms_p99},
                    {"mean_abs_jerk_mps3", s.mean_abs_jerk_mps3},
                    {"mean_abs_steering_rate_radps", s.mean_abs_steering_rate_radps},
                    {"fallback_rate", s.fallback_rate},
                    {"fallback_reasons", s.fallback_reasons},
                    {"failure_causes", s.failure_causes}});
  }
  return {{"summaries", rows}};
}

namespace {

void write_paired_markdown(std::ostream& out, const std::vector<Summary>& summaries,
                           const std::vector<ScenarioResult>& results) {
  const std::size_t g = summaries.size();
  if (g < 2 || results.empty()) return;
  std::vector<std::vector<ScenarioResult>> rows(g);
  for (const auto& r : results) {
    for (std::size_t i = 0; i < g; ++i) {
      const Summary& s = summaries[i];
      if (r.method == s.method && r.planner == s.planner && r.perception == s.perception) rows[i].push_back(r);
    }
  }
  const auto name = [&](std::size_t i) {
    return summaries[i].method + " / " + summaries[i].planner + " / " + summaries[i].perception;
  };
  out << "\n" << kPairedTestsNote << "\n\n| A | B | pairs | only A | only B | p |\n|---|---|---|---|---|---|\n";
  const std::size_t firsts = g > 6 ? 1 : g;  // beyond 6 groups: each against the first only
  for (std::size_t i = 0; i < firsts; ++i) {
    for (std::size_t j = i + 1; j < g; ++j) {
      const PairedSuccess p = paired_success(rows[i], rows[j]);
      out << "| " << name(i) << " | " << name(j) << " | " << p.pairs << " | " << p.only_a << " | " << p.only_b << " | "
          << fmt(p.p, "%.3f") << (p.p < 0.05 ? " *" : "") << " |\n";
    }
  }
}

}  // namespace

void write_summary_markdown(std::ostream& out, const std::vector<Summary>& summaries,
                            const std::vector<ScenarioResult>& results) {
  out << "| method | planner | perception | n | SR | SR incl. late | CR | off-road | timeout | AS (m/s) | "
         "plan ms mean | plan ms p99 | jerk (m/s³) | steer rate (rad/s) | fallback |\n";
  out << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : summaries) {
    out << "| " << s.method << " | " << s.planner << " | " << s.perception << " | " << s.n << " | " << fmt(s.sr, "%.3f")
        << " [" << fmt(s.sr_ci95_lo, "%.3f") << ", " << fmt(s.sr_ci95_hi, "%.3f") << "] | "
        << fmt(s.sr_incl_late, "%.3f") << " | " << fmt(s.cr, "%.3f") << " [" << fmt(s.cr_ci95_lo, "%.3f") << ", "
        << fmt(s.cr_ci95_hi, "%.3f") << "] | " << fmt(s.off_road_rate, "%.3f") << " | " << fmt(s.timeout_rate, "%.3f")
        << " | " << fmt(s.as_mps, "%.3f") << " | " << fmt(s.plan_ms_mean, "%.3f") << " | "
        << fmt(s.plan_ms_p99, "%.3f") << " | " << fmt(s.mean_abs_jerk_mps3, "%.3f") << " | "
        << fmt(s.mean_abs_steering_rate_radps, "%.4f") << " | " << fmt(s.fallback_rate, "%.3f") << " |\n";
  }
  // Footnotes, each only when some row has something to say.
  const auto footnote = [&](const std::string& title, const auto& value_of) {
    std::string line;
    for (const auto& s : summaries) {
      const std::string v = value_of(s);
      if (!v.empty()) line += " " + s.method + "/" + s.planner + ": " + v + ";";
    }
    if (!line.empty()) out << "\n" << title << line << "\n";
  };
  const auto nonzero = [](int n) { return n > 0 ? std::to_string(n) : std::string(); };
  footnote("Fallback reasons (planned steps):", [](const Summary& s) { return s.fallback_reasons; });
  footnote("Runs that could not be evaluated (outcome `error`, excluded from n):",
           [&](const Summary& s) { return nonzero(s.errors); });
  footnote("Scenarios skipped (no planning problem, an initial state in collision or off the road, or no route; "
           "excluded from n, reasons in results.csv):",
           [&](const Summary& s) { return nonzero(s.skipped); });
  out << "\n";
  write_failure_table_markdown(out, summaries);
  write_paired_markdown(out, summaries, results);
  out << "\nSR: success inside the goal's time interval; SR incl. late: also reached after it; CR: collision or "
         "off-road. Brackets: Wilson 95 % intervals.\n";
}


void write_failure_table_markdown(std::ostream& out, const std::vector<Summary>& summaries) {
  static const std::vector<std::pair<const char*, const char*>> kCauses = {
      {"never_reached", "timeout: never reached"}, {"orientation", "timeout: orientation"},
      {"velocity", "timeout: velocity"},          {"missed_in_time", "timeout: missed in time"},
      {"rear_ended", "collision: rear-ended"},    {"hit_while_standing", "collision: hit while standing"},
      {"ego_at_fault", "collision: ego at fault"}, {"off_road", "off-road"},
      {"late", "late"}};
  out << "Failure causes (runs that did not succeed, of n):\n\n| method | planner | perception | n |";
  for (const auto& c : kCauses) out << " " << c.second << " |";
  out << " other |\n|---|---|---|---|";
  for (std::size_t i = 0; i <= kCauses.size(); ++i) out << "---|";
  out << "\n";
  for (const auto& s : summaries) {
    std::map<std::string, int> counts;
    add_counts(s.failure_causes, counts);
    out << "| " << s.method << " | " << s.planner << " | " << s.perception << " | " << s.n << " |";
    int other = 0;
    for (const auto& [name, n] : counts) {
      bool known = false;
      for (const auto& c : kCauses) known = known || name == c.first;
      if (!known) other += n;
    }
    for (const auto& c : kCauses) {
      const auto it = counts.find(c.first);
      out << " " << (it == counts.end() ? 0 : it->second) << " |";
    }
    out << " " << other << " |\n";
  }
}

std::vector<Summary> write_result_dir(const std::filesystem::path& dir, std::vector<ScenarioResult> results,
                                      std::vector<StepTime> steps) {
  std::filesystem::create_directories(dir);
  sort_results(results);
  sort_steps(steps);
  std::ostringstream r, s, m;
  write_results_csv(r, results);
  write_steps_csv(s, steps);
  write_file_atomically(dir / "results.csv", r.str());
  write_file_atomically(dir / "steps.csv", s.str());
  // Summarise what the files hold (values as printed), so a merge of shards gives the same numbers.
  const auto written = read_results_csv(dir / "results.csv");
  const auto summaries = summarize(written, read_steps_csv(dir / "steps.csv"));
  write_summary_markdown(m, summaries, written);
  write_file_atomically(dir / "summary.json", summary_json(summaries).dump(2) + "\n");
  write_file_atomically(dir / "summary.md", m.str());
  return summaries;
}

void read_result_dir(const std::filesystem::path& dir, std::vector<ScenarioResult>& results, std::vector<StepTime>& steps) {
  auto r = read_results_csv(dir / "results.csv");
  results.insert(results.end(), r.begin(), r.end());
  const auto sp = dir / "steps.csv";
  std::error_code ec;
  if (std::filesystem::exists(sp, ec)) {
    auto s = read_steps_csv(sp);
    steps.insert(steps.end(), s.begin(), s.end());
  }
}

bool has_outcome(const ScenarioResult& r) { return r.outcome != "error" && r.outcome != "skipped"; }
bool counts_as_success(const std::string& outcome) { return outcome == "success"; }
bool counts_as_crash(const std::string& outcome) { return outcome == "collision" || outcome == "off_road"; }

CellFigures cell_figures(const std::vector<ScenarioResult>& all, int samples, std::uint64_t seed) {
  std::vector<const ScenarioResult*> rs;
  for (const auto& r : all) {
    if (has_outcome(r)) rs.push_back(&r);
  }
  CellFigures f;
  f.n = static_cast<int>(rs.size());
  if (rs.empty()) return f;
  const auto stats = [&](const std::vector<std::size_t>* pick, double& sr, double& cr, double& as) {
    const std::size_t n = rs.size();
    double s = 0.0, c = 0.0, v = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const ScenarioResult& r = *rs[pick != nullptr ? (*pick)[i] : i];
      s += counts_as_success(r.outcome) ? 1.0 : 0.0;
      c += counts_as_crash(r.outcome) ? 1.0 : 0.0;
      v += r.mean_speed_mps;
    }
    sr = s / static_cast<double>(n), cr = c / static_cast<double>(n), as = v / static_cast<double>(n);
  };
  stats(nullptr, f.sr, f.cr, f.as_mps);
  double plan_sum = 0.0;
  int plan_n = 0;
  for (const auto* r : rs) plan_sum += r->plan_ms_mean * r->steps, plan_n += r->steps;
  f.plan_ms_mean = plan_n > 0 ? plan_sum / plan_n : 0.0;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> u(0, rs.size() - 1);
  std::vector<double> srs, crs, ass;
  std::vector<std::size_t> pick(rs.size());
  for (int b = 0; b < samples; ++b) {
    for (auto& i : pick) i = u(rng);
    double sr = 0, cr = 0, as = 0;
    stats(&pick, sr, cr, as);
    srs.push_back(sr), crs.push_back(cr), ass.push_back(as);
  }
  const auto pct = [](std::vector<double>& v, double q) {
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
  };
  f.sr_lo = pct(srs, 0.025), f.sr_hi = pct(srs, 0.975);
  f.cr_lo = pct(crs, 0.025), f.cr_hi = pct(crs, 0.975);
  f.as_lo = pct(ass, 0.025), f.as_hi = pct(ass, 0.975);
  return f;
}

double mcnemar_exact_p(int only_a, int only_b) {
  if (only_a < 0 || only_b < 0) throw std::invalid_argument("mcnemar_exact_p: negative counts");
  const int n = only_a + only_b;
  if (n == 0) return 1.0;
  const int k = std::min(only_a, only_b);
  // P(X <= k), X ~ Bin(n, 1/2), summed in log space (n reaches the thousands).
  double tail = 0.0;
  for (int i = 0; i <= k; ++i) {
    tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) - n * std::log(2.0));
  }
  return std::min(1.0, 2.0 * tail);
}

PairedSuccess paired_success(const std::vector<ScenarioResult>& a, const std::vector<ScenarioResult>& b) {
  std::map<std::pair<std::string, int>, bool> in_b;
  for (const auto& r : b) {
    if (has_outcome(r)) in_b[{r.file, r.planning_problem}] = counts_as_success(r.outcome);
  }
  PairedSuccess out;
  for (const auto& r : a) {
    if (!has_outcome(r)) continue;
    const auto it = in_b.find({r.file, r.planning_problem});
    if (it == in_b.end()) continue;
    ++out.pairs;
    const bool sa = counts_as_success(r.outcome);
    out.only_a += sa && !it->second ? 1 : 0;
    out.only_b += !sa && it->second ? 1 : 0;
  }
  out.p = mcnemar_exact_p(out.only_a, out.only_b);
  return out;
}

}  // namespace uap::experiments
