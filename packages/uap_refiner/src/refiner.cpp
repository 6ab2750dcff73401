// Refiner: Ipopt application setup, the serialised solve, acceptance and fallback.
#include "uap_refiner/refiner.hpp"

#include "uap_refiner/nlp.hpp"

#include <IpUtils.hpp>
#include <malloc.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

// Ipopt 3.11 times every sub-task of every iteration (TimedTask::Start / End) with CpuTime() and
// SysTime(), each a getrusage system call: about 1 800 calls per solve, 1.35 us each on this
// machine, and nothing reads the result (the refiner prints no statistics and enforces its CPU
// limit itself, in RefinerNlp's iteration callback). Ipopt >= 3.14 can switch the timing off
// (option timing_statistics); 3.11 cannot, but it calls both through its PLT, so these
// definitions in the executable take their place (the link exports them, see CMakeLists.txt).
// CpuTime() reads the steady clock instead (a solve runs on one thread, so on an idle core this
// is its CPU time); SysTime() is 0. Ipopt's iterates depend on neither. Test:
// IpoptClock.IpoptsTimingReadsTheSteadyClock.
namespace Ipopt {
Number CpuTime() {
  return std::chrono::duration<Number>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
Number SysTime() { return 0.0; }
}  // namespace Ipopt

namespace uap::refiner {

std::mutex& ipopt_mutex() {
  static std::mutex m;
  return m;
}

const char* to_string(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "unknown";
}

Ipopt::SmartPtr<Ipopt::IpoptApplication> make_ipopt_application(const RefinerConfig& config) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::SmartPtr<Ipopt::OptionsList> o = app->Options();
  // built-in defaults = third_party_configs/ipopt/ipopt.opt (used when no file is named)
  o->SetStringValue("hessian_approximation", "exact");
  o->SetStringValue("linear_solver", "mumps");
  o->SetStringValue("mu_strategy", "monotone");
  o->SetIntegerValue("max_iter", 40);
  o->SetNumericValue("max_cpu_time", 0.15);
  o->SetNumericValue("tol", 1e-6);
  o->SetNumericValue("constr_viol_tol", 1e-6);
  o->SetNumericValue("acceptable_tol", 1e-4);
  o->SetIntegerValue("acceptable_iter", 5);
  o->SetNumericValue("acceptable_constr_viol_tol", 1e-5);
  o->SetIntegerValue("print_level", 0);
  o->SetStringValue("sb", "yes");
  // the file is read from a stream: Initialize(file) would announce it on stdout every solve, and
  // Initialize() alone would read ./ipopt.opt of the working directory
  const std::string& file = config.ipopt_options_file;
  std::stringstream text;
  double file_cpu_time = 0.15;
  if (!file.empty()) {
    std::ifstream in(file);
    if (!in.good()) throw std::invalid_argument("refiner: cannot read the Ipopt options file '" + file + "'");
    // Ipopt lets an options file's values win over SetXValue: drop the lines of the caps
    // refiner.yaml overrides so that its values apply. max_cpu_time is always taken out of the
    // file (the refiner enforces it per solve, see take_time_limit) and set below.
    std::string line;
    while (std::getline(in, line)) {
      std::istringstream words(line);
      std::string name;
      words >> name;
      if (name == "max_cpu_time") {
        double value = 0.0;
        if (!(words >> value) || !(value > 0.0)) {
          throw std::invalid_argument("refiner: bad max_cpu_time in the Ipopt options file '" + file + "'");
        }
        file_cpu_time = value;
        continue;
      }
      if (name == "max_iter" && config.max_iter > 0) continue;
      text << line << '\n';
    }
  }
  if (app->Initialize(text) != Ipopt::Solve_Succeeded) {
    throw std::invalid_argument("refiner: Ipopt rejected the options file '" + file + "'");
  }
  if (config.max_iter > 0) o->SetIntegerValue("max_iter", config.max_iter);
  o->SetNumericValue("max_cpu_time", config.max_cpu_time_s > 0.0 ? config.max_cpu_time_s : file_cpu_time);
  return app;
}

namespace {
// Ipopt 3.11 measures max_cpu_time from the first solve of an application, so it would stop every
// ReOptimizeTNLP once the first solves had used the limit in total: the refiner takes the limit out of Ipopt and
// enforces it per solve in the NLP's iteration callback instead.
double take_time_limit(Ipopt::IpoptApplication& app) {
  double limit = 0.0;
  app.Options()->GetNumericValue("max_cpu_time", limit, "");
  app.Options()->SetNumericValue("max_cpu_time", 1e6);
  return limit;
}
}

struct Refiner::Solver {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  // The NLP of the last solve: re-solved with ReOptimizeTNLP and warm_start_same_structure while
  // N is unchanged: Ipopt keeps the TNLP adapter's index maps and allocations (the structure is
  // fixed by N). It still repeats MUMPS's symbolic analysis every solve (3.11 has no option against it).
  Ipopt::SmartPtr<RefinerNlp> nlp;
  double time_limit_s = 0.15;  // per solve, enforced by RefinerNlp's iteration callback
  // The last accepted solve (RefinerConfig::warm_start_previous): its point and start time.
  NlpPoint last;
  double last_t0_s = 0.0;
  int last_N = -1;
};

namespace {
// MUMPS allocates and frees its work arrays in every factorisation; with glibc's default dynamic
// mmap threshold each of them is a fresh mmap, zeroed pages and a munmap (measured: a fifth of a
// solve in the kernel). Keeping allocations up to 32 MiB on the heap, not trimmed below 64 MiB,
// cut the median solve by about 20 % (bench_refiner). Process-wide, set once.
void keep_solver_memory_on_the_heap() {
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 64 << 20);
    mallopt(M_TOP_PAD, 16 << 20);
  });
}
}  // namespace

Refiner::Refiner(RefinerConfig config) : config_(std::move(config)), solver_(std::make_shared<Solver>()) {
  keep_solver_memory_on_the_heap();
  // fails at construction, not in the first planning cycle, on a bad options file
  const std::lock_guard<std::mutex> lock(ipopt_mutex());
  solver_->app = make_ipopt_application(config_);
  solver_->time_limit_s = take_time_limit(*solver_->app);
}

RefineResult Refiner::refine(const core::PlanningContext& ctx, const core::Trajectory& warm_start,
                             double desired_speed_mps, const Corridor* corridor,
                             const LateralTarget& lateral_target) const {
  const auto t0 = std::chrono::steady_clock::now();
  RefineResult r =
      solve(build_problem(ctx, warm_start, desired_speed_mps, config_, corridor, lateral_target), warm_start);
  r.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

RefineResult Refiner::solve(const RefinerProblem& problem, const core::Trajectory& warm_start) const {
  const auto t0 = std::chrono::steady_clock::now();
  RefineResult r;
  Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
  const std::lock_guard<std::mutex> lock(ipopt_mutex());
  Ipopt::SmartPtr<RefinerNlp>& nlp = solver_->nlp;
  const bool same_structure = IsValid(nlp) && nlp->problem().N == problem.N;
  // The previous cycle's solution one step on, when it was this problem's predecessor.
  NlpPoint start;
  if (config_.warm_start_previous && solver_->last_N == problem.N &&
      std::abs(problem.initial.t_s - (solver_->last_t0_s + problem.dt_s)) < 1e-6) {
    start = shifted_by_one_step(solver_->last, problem.N, problem.dt_s);
  }
  const bool warm = !start.empty();
  r.warm_started = warm;
  Ipopt::OptionsList& options = *solver_->app->Options();
  options.SetStringValue("warm_start_init_point", warm ? "yes" : "no");
  options.SetNumericValue("mu_init", warm ? config_.warm_start_mu_init : 0.1);
  if (warm) {
    options.SetNumericValue("warm_start_bound_push", 1e-6);
    options.SetNumericValue("warm_start_mult_bound_push", 1e-6);
  }
  try {
    if (same_structure) {
      nlp->set_problem(problem);
      nlp->set_start_point(std::move(start));
      nlp->set_time_limit(solver_->time_limit_s);
      options.SetStringValue("warm_start_same_structure", "yes");
      status = solver_->app->ReOptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
    } else {
      nlp = new RefinerNlp(problem);
      nlp->set_start_point(std::move(start));
      nlp->set_time_limit(solver_->time_limit_s);
      options.SetStringValue("warm_start_same_structure", "no");
      status = solver_->app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
    }
  } catch (const std::exception&) {
    status = Ipopt::NonIpopt_Exception_Thrown;
  } catch (const Ipopt::IpoptException&) {
    status = Ipopt::Unrecoverable_Exception;
  }
  r.ipopt_status = to_string(status);
  r.iterations = nlp->iterations();
  r.objective = nlp->final_objective();
  const std::vector<double>& z = nlp->solution();
  bool finite = z.size() == static_cast<std::size_t>(nlp->num_vars());
  for (double v : z) finite = finite && std::isfinite(v);
  const bool converged = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  solver_->last_N = -1;
  if (converged && finite) {
    solver_->last = nlp->final_point();
    solver_->last_t0_s = problem.initial.t_s;
    solver_->last_N = problem.N;
    r.accepted = true;
    r.trajectory.dt_s = problem.dt_s;
    r.trajectory.states.resize(static_cast<std::size_t>(problem.N + 1));
    r.trajectory.states[0] = problem.initial;
    for (int k = 1; k <= problem.N; ++k) {
      const double* s = z.data() + RefinerNlp::kVarsPerStep * k;
      // a state carries the inputs that brought it there (u_{k-1}): the ego executes state 1, so
      // the next cycle's initial a / kappa are the inputs actually applied, which the jerk and
      // steering-rate terms difference against
      const int u = RefinerNlp::kVarsPerStep * (k - 1);
      core::State& out = r.trajectory.states[static_cast<std::size_t>(k)];
      out.t_s = problem.initial.t_s + static_cast<double>(k) * problem.dt_s;
      out.x = s[0];
      out.y = s[1];
      out.yaw = core::wrap_angle(s[2]);
      out.v = s[3];
      out.a = z[static_cast<std::size_t>(u + 4)];
      out.curvature = z[static_cast<std::size_t>(u + 5)];
    }
  } else {
    r.accepted = false;
    const bool out_of_time =
        status == Ipopt::Maximum_CpuTime_Exceeded || (status == Ipopt::User_Requested_Stop && nlp->time_limit_hit());
    r.reason = out_of_time ? "cpu_limit" : "nlp_failed";
    if (out_of_time) r.ipopt_status = "Maximum_CpuTime_Exceeded";
    r.trajectory = warm_start;
  }
  // after an error inside Ipopt its internal state is not trusted for a re-solve
  if (status <= Ipopt::Not_Enough_Degrees_Of_Freedom) nlp = nullptr;
  r.solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace uap::refiner
