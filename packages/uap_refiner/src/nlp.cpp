// RefinerNlp: objective, constraints and their exact first and second derivatives.
#include "uap_refiner/nlp.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <utility>

namespace uap::refiner {

namespace {

constexpr double kInf = 1e19;  // Ipopt's default nlp_upper_bound_inf

// CPU time of the calling thread [s]: the solve's own time, whatever else the machine runs
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// variable index of (step k, local slot p): x 0, y 1, yaw 2, v 3, a 4, kappa 5
constexpr int var(int k, int p) { return RefinerNlp::kVarsPerStep * k + p; }
enum Slot : int { X = 0, Y = 1, PSI = 2, V = 3, A = 4, K = 5 };
// lower-triangular index of (p, q), p >= q, inside a step's dense 6x6 (or 4x4) Hessian block
constexpr int tri(int p, int q) { return p * (p + 1) / 2 + q; }

struct RiskEval {
  double value = 0.0;
  Eigen::Vector2d grad = Eigen::Vector2d::Zero();
  Eigen::Matrix2d hess = Eigen::Matrix2d::Zero();
};

// c exp(-1/2 r^T A r): gradient -f A r, Hessian f (A r r^T A - A)
RiskEval eval_risk(const RiskTerm& t, double x, double y, bool derivatives) {
  RiskEval e;
  const Eigen::Vector2d r(x - t.mean.x(), y - t.mean.y());
  const Eigen::Vector2d ar = t.precision * r;
  e.value = t.coeff * std::exp(-0.5 * r.dot(ar));
  if (derivatives) {
    e.grad = -e.value * ar;
    e.hess = e.value * (ar * ar.transpose() - t.precision);
  }
  return e;
}

// Smooth |r|: sqrt(r^2 + eps^2) - eps, its first and second derivative in r.
struct SmoothAbs {
  double value, d1, d2;
};
SmoothAbs smooth_abs(double r, double eps) {
  const double q = std::sqrt(r * r + eps * eps);
  return {q - eps, r / q, eps * eps / (q * q * q)};
}

}  // namespace

RefinerNlp::RefinerNlp(RefinerProblem problem) { set_problem(std::move(problem)); }

void RefinerNlp::set_problem(RefinerProblem problem) {
  problem_ = std::move(problem);
  status_ = Ipopt::INTERNAL_ERROR;
  solution_.clear();
  final_objective_ = 0.0;
  iterations_ = 0;
  final_point_ = {};
  start_point_ = {};
  risk_by_step_.assign(static_cast<std::size_t>(problem_.N + 1), {});
  for (std::size_t i = 0; i < problem_.risk.size(); ++i) {
    const int k = problem_.risk[i].step;
    if (k >= 1 && k <= problem_.N) risk_by_step_[static_cast<std::size_t>(k)].push_back(static_cast<int>(i));
  }
}

bool RefinerNlp::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                              IndexStyleEnum& index_style) {
  n = num_vars();
  m = num_constraints();
  nnz_jac_g = nnz_jac();
  nnz_h_lag = nnz_hess();
  index_style = C_STYLE;
  return true;
}

bool RefinerNlp::get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                                 Ipopt::Number* g_l, Ipopt::Number* g_u) {
  if (n != num_vars() || m != num_constraints()) return false;
  const auto& p = problem_;
  for (int k = 0; k <= p.N; ++k) {
    x_l[var(k, X)] = -kInf, x_u[var(k, X)] = kInf;
    x_l[var(k, Y)] = -kInf, x_u[var(k, Y)] = kInf;
    x_l[var(k, PSI)] = -kInf, x_u[var(k, PSI)] = kInf;
    x_l[var(k, V)] = 0.0, x_u[var(k, V)] = p.v_max_mps;
    if (k < p.N) {
      x_l[var(k, A)] = p.a_min_mps2, x_u[var(k, A)] = p.a_max_mps2;
      x_l[var(k, K)] = -p.max_curvature, x_u[var(k, K)] = p.max_curvature;
    }
  }
  x_l[mean_speed_index()] = 0.0, x_u[mean_speed_index()] = p.v_max_mps;
  // the initial state is fixed (Ipopt removes fixed variables from the problem)
  const double init[4] = {p.initial.x, p.initial.y, p.initial.yaw, p.initial.v};
  for (int i = 0; i < 4; ++i) x_l[i] = x_u[i] = init[i];

  for (int k = 0; k < p.N; ++k) {
    double* lo = g_l + 7 * k;
    double* hi = g_u + 7 * k;
    for (int i = 0; i < 4; ++i) lo[i] = hi[i] = 0.0;  // dynamics
    lo[4] = -kInf, hi[4] = p.a_power_limit;           // a v <= a_max v_switch
    if (p.max_lateral_acceleration_mps2 > 0.0) {
      lo[5] = -p.max_lateral_acceleration_mps2, hi[5] = p.max_lateral_acceleration_mps2;
    } else {
      lo[5] = -kInf, hi[5] = kInf;
    }
    const CorridorRow& c = p.corridor[static_cast<std::size_t>(k + 1)];
    lo[6] = c.d_lo, hi[6] = c.d_hi;
  }
  g_l[7 * p.N] = g_u[7 * p.N] = 0.0;  // v_bar = mean speed
  return true;
}

bool RefinerNlp::get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                                    Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) {
  if (n != num_vars() || m != num_constraints()) return false;
  const NlpPoint& w = start_point_;
  const bool warm = w.x.size() == static_cast<std::size_t>(n) && w.z_l.size() == static_cast<std::size_t>(n) &&
                    w.z_u.size() == static_cast<std::size_t>(n) && w.lambda.size() == static_cast<std::size_t>(m);
  if ((init_z || init_lambda) && !warm) return false;  // multipliers only with a warm point
  if (warm) {
    if (init_x) std::copy(w.x.begin(), w.x.end(), x);
    if (init_z) {
      std::copy(w.z_l.begin(), w.z_l.end(), z_L);
      std::copy(w.z_u.begin(), w.z_u.end(), z_U);
    }
    if (init_lambda) std::copy(w.lambda.begin(), w.lambda.end(), lambda);
    return true;
  }
  if (!init_x) return false;
  const auto& p = problem_;
  for (int k = 0; k <= p.N; ++k) {
    const core::State& s = k == 0 ? p.initial : p.warm[static_cast<std::size_t>(k)];
    x[var(k, X)] = s.x;
    x[var(k, Y)] = s.y;
    x[var(k, PSI)] = s.yaw;
    x[var(k, V)] = s.v;
    if (k < p.N) {
      const core::State& u = p.warm[static_cast<std::size_t>(k)];
      x[var(k, A)] = u.a;
      x[var(k, K)] = u.curvature;
    }
  }
  double vsum = 0.0;
  for (int k = 1; k <= p.N; ++k) vsum += x[var(k, V)];
  x[mean_speed_index()] = vsum / p.N;
  return true;
}

double RefinerNlp::objective(const double* z) const {
  const auto& p = problem_;
  const auto& w = p.weights;
  const double L = p.wheelbase_m;
  double f = 0.0;
  for (int k = 1; k <= p.N; ++k) {
    const double dv = z[var(k, V)] - p.desired_speed_mps;
    const CorridorRow& c = p.corridor[static_cast<std::size_t>(k)];
    const double d = c.normal.x() * (z[var(k, X)] - c.ref_point.x()) + c.normal.y() * (z[var(k, Y)] - c.ref_point.y());
    const double dl = d - c.d_target;
    const double dpsi = z[var(k, PSI)] - c.heading;
    f += w.speed * dv * dv + w.lateral * dl * dl + w.heading * dpsi * dpsi;
    for (int i : risk_by_step_[static_cast<std::size_t>(k)]) {
      f += eval_risk(p.risk[static_cast<std::size_t>(i)], z[var(k, X)], z[var(k, Y)], false).value;
    }
  }
  const double dvbar = z[mean_speed_index()] - p.desired_speed_mps;
  f += w.mean_speed * dvbar * dvbar;
  for (int k = 0; k < p.N; ++k) {
    const double a = z[var(k, A)];
    const double kap = z[var(k, K)];
    const double a_prev = k == 0 ? p.initial.a : z[var(k - 1, A)];
    const double k_prev = k == 0 ? p.initial.curvature : z[var(k - 1, K)];
    const double jerk = (a - a_prev) / p.dt_s;
    const double steer_rate = L * (kap - k_prev) / p.dt_s;
    f += w.jerk * jerk * jerk + w.steering_rate * steer_rate * steer_rate + w.acceleration * a * a +
         w.curvature * L * L * kap * kap;
    if (w.steering_rate_abs > 0.0) f += w.steering_rate_abs * smooth_abs(steer_rate, w.steering_rate_abs_eps).value;
  }
  return f;
}

bool RefinerNlp::eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) {
  if (n != num_vars()) return false;
  obj_value = objective(x);
  return std::isfinite(obj_value);
}

bool RefinerNlp::eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) {
  if (n != num_vars()) return false;
  const auto& p = problem_;
  const auto& w = p.weights;
  const double L = p.wheelbase_m;
  for (int i = 0; i < n; ++i) grad_f[i] = 0.0;
  for (int k = 1; k <= p.N; ++k) {
    grad_f[var(k, V)] += 2.0 * w.speed * (x[var(k, V)] - p.desired_speed_mps);
    const CorridorRow& c = p.corridor[static_cast<std::size_t>(k)];
    const double d = c.normal.x() * (x[var(k, X)] - c.ref_point.x()) + c.normal.y() * (x[var(k, Y)] - c.ref_point.y());
    grad_f[var(k, X)] += 2.0 * w.lateral * (d - c.d_target) * c.normal.x();
    grad_f[var(k, Y)] += 2.0 * w.lateral * (d - c.d_target) * c.normal.y();
    grad_f[var(k, PSI)] += 2.0 * w.heading * (x[var(k, PSI)] - c.heading);
    for (int i : risk_by_step_[static_cast<std::size_t>(k)]) {
      const RiskEval e = eval_risk(p.risk[static_cast<std::size_t>(i)], x[var(k, X)], x[var(k, Y)], true);
      grad_f[var(k, X)] += e.grad.x();
      grad_f[var(k, Y)] += e.grad.y();
    }
  }
  grad_f[mean_speed_index()] = 2.0 * w.mean_speed * (x[mean_speed_index()] - p.desired_speed_mps);
  const double cj = w.jerk / (p.dt_s * p.dt_s);
  const double cs = w.steering_rate * L * L / (p.dt_s * p.dt_s);
  for (int k = 0; k < p.N; ++k) {
    const double a = x[var(k, A)];
    const double kap = x[var(k, K)];
    const double da = a - (k == 0 ? p.initial.a : x[var(k - 1, A)]);
    const double dk = kap - (k == 0 ? p.initial.curvature : x[var(k - 1, K)]);
    // d r / d kappa_k = L / dt, d r / d kappa_{k-1} = -L / dt
    const double gabs = w.steering_rate_abs > 0.0
                            ? w.steering_rate_abs * smooth_abs(L * dk / p.dt_s, w.steering_rate_abs_eps).d1 * L / p.dt_s
                            : 0.0;
    grad_f[var(k, A)] += 2.0 * cj * da + 2.0 * w.acceleration * a;
    grad_f[var(k, K)] += 2.0 * cs * dk + 2.0 * w.curvature * L * L * kap + gabs;
    if (k > 0) {
      grad_f[var(k - 1, A)] -= 2.0 * cj * da;
      grad_f[var(k - 1, K)] -= 2.0 * cs * dk + gabs;
    }
  }
  return true;
}

bool RefinerNlp::eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) {
  if (n != num_vars() || m != num_constraints()) return false;
  const auto& p = problem_;
  const double dt = p.dt_s;
  for (int k = 0; k < p.N; ++k) {
    const double psi = x[var(k, PSI)], v = x[var(k, V)], a = x[var(k, A)], kap = x[var(k, K)];
    double* gk = g + 7 * k;
    gk[0] = x[var(k + 1, X)] - x[var(k, X)] - dt * v * std::cos(psi);
    gk[1] = x[var(k + 1, Y)] - x[var(k, Y)] - dt * v * std::sin(psi);
    gk[2] = x[var(k + 1, PSI)] - psi - dt * v * kap;
    gk[3] = x[var(k + 1, V)] - v - dt * a;
    gk[4] = a * v;
    gk[5] = kap * v * v;
    const CorridorRow& c = p.corridor[static_cast<std::size_t>(k + 1)];
    gk[6] = c.normal.x() * (x[var(k + 1, X)] - c.ref_point.x()) + c.normal.y() * (x[var(k + 1, Y)] - c.ref_point.y());
  }
  double vsum = 0.0;
  for (int k = 1; k <= p.N; ++k) vsum += x[var(k, V)];
  g[7 * p.N] = vsum / p.N - x[mean_speed_index()];
  return true;
}

bool RefinerNlp::eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Index nele_jac,
                            Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) {
  if (n != num_vars() || m != num_constraints() || nele_jac != nnz_jac()) return false;
  const auto& p = problem_;
  const double dt = p.dt_s;
  if (values == nullptr) {
    int e = 0;
    auto put = [&](int row, int col) { iRow[e] = row, jCol[e] = col, ++e; };
    for (int k = 0; k < p.N; ++k) {
      const int r = 7 * k;
      put(r, var(k + 1, X)), put(r, var(k, X)), put(r, var(k, PSI)), put(r, var(k, V));
      put(r + 1, var(k + 1, Y)), put(r + 1, var(k, Y)), put(r + 1, var(k, PSI)), put(r + 1, var(k, V));
      put(r + 2, var(k + 1, PSI)), put(r + 2, var(k, PSI)), put(r + 2, var(k, V)), put(r + 2, var(k, K));
      put(r + 3, var(k + 1, V)), put(r + 3, var(k, V)), put(r + 3, var(k, A));
      put(r + 4, var(k, A)), put(r + 4, var(k, V));
      put(r + 5, var(k, K)), put(r + 5, var(k, V));
      put(r + 6, var(k + 1, X)), put(r + 6, var(k + 1, Y));
    }
    for (int k = 1; k <= p.N; ++k) put(7 * p.N, var(k, V));
    put(7 * p.N, mean_speed_index());
    return e == nele_jac;
  }
  int e = 0;
  for (int k = 0; k < p.N; ++k) {
    const double psi = x[var(k, PSI)], v = x[var(k, V)], a = x[var(k, A)], kap = x[var(k, K)];
    const double c = std::cos(psi), s = std::sin(psi);
    const double row[21] = {1.0, -1.0, dt * v * s,  -dt * c,  //
                            1.0, -1.0, -dt * v * c, -dt * s,  //
                            1.0, -1.0, -dt * kap,   -dt * v,  //
                            1.0, -1.0, -dt,                   //
                            v,   a,                           //
                            v * v, 2.0 * kap * v,             //
                            p.corridor[static_cast<std::size_t>(k + 1)].normal.x(),
                            p.corridor[static_cast<std::size_t>(k + 1)].normal.y()};
    for (double val : row) values[e++] = val;
  }
  for (int k = 1; k <= p.N; ++k) values[e++] = 1.0 / p.N;
  values[e++] = -1.0;
  return true;
}

bool RefinerNlp::eval_h(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index m,
                        const Ipopt::Number* lambda, bool, Ipopt::Index nele_hess, Ipopt::Index* iRow,
                        Ipopt::Index* jCol, Ipopt::Number* values) {
  if (n != num_vars() || m != num_constraints() || nele_hess != nnz_hess()) return false;
  const auto& p = problem_;
  const int N = p.N;
  const int cross = 21 * N + 10;  // first (a_k, a_{k-1}) / (kappa_k, kappa_{k-1}) entry
  if (values == nullptr) {
    int e = 0;
    for (int k = 0; k <= N; ++k) {
      const int slots = k < N ? 6 : 4;
      for (int pp = 0; pp < slots; ++pp) {
        for (int q = 0; q <= pp; ++q) iRow[e] = var(k, pp), jCol[e] = var(k, q), ++e;
      }
    }
    for (int k = 1; k < N; ++k) {
      iRow[e] = var(k, A), jCol[e] = var(k - 1, A), ++e;
      iRow[e] = var(k, K), jCol[e] = var(k - 1, K), ++e;
    }
    iRow[e] = jCol[e] = mean_speed_index(), ++e;
    return e == nele_hess;
  }
  for (int i = 0; i < nele_hess; ++i) values[i] = 0.0;
  const auto& w = p.weights;
  const double L = p.wheelbase_m;
  const double dt = p.dt_s;
  const double cj = 2.0 * obj_factor * w.jerk / (dt * dt);
  const double cs = 2.0 * obj_factor * w.steering_rate * L * L / (dt * dt);
  values[nele_hess - 1] = 2.0 * obj_factor * w.mean_speed;  // v_bar (the mean constraint is linear)
  for (int k = 0; k <= N; ++k) {
    double* h = values + 21 * k;
    if (k >= 1) {
      h[tri(V, V)] += 2.0 * obj_factor * w.speed;
      const Eigen::Vector2d& nrm = p.corridor[static_cast<std::size_t>(k)].normal;
      const double cl = 2.0 * obj_factor * w.lateral;
      h[tri(X, X)] += cl * nrm.x() * nrm.x();
      h[tri(Y, X)] += cl * nrm.y() * nrm.x();
      h[tri(Y, Y)] += cl * nrm.y() * nrm.y();
      h[tri(PSI, PSI)] += 2.0 * obj_factor * w.heading;
      for (int i : risk_by_step_[static_cast<std::size_t>(k)]) {
        const RiskEval r = eval_risk(p.risk[static_cast<std::size_t>(i)], x[var(k, X)], x[var(k, Y)], true);
        h[tri(X, X)] += obj_factor * r.hess(0, 0);
        h[tri(Y, X)] += obj_factor * r.hess(1, 0);
        h[tri(Y, Y)] += obj_factor * r.hess(1, 1);
      }
    }
    if (k == N) break;
    // input costs: the diagonal of the differences and the regularisers, the off-diagonal below
    h[tri(A, A)] += cj + 2.0 * obj_factor * w.acceleration + (k + 1 < N ? cj : 0.0);
    h[tri(K, K)] += cs + 2.0 * obj_factor * w.curvature * L * L + (k + 1 < N ? cs : 0.0);
    if (k >= 1) {
      values[cross + 2 * (k - 1)] -= cj;
      values[cross + 2 * (k - 1) + 1] -= cs;
    }
    if (w.steering_rate_abs > 0.0) {
      // the smooth |r_k| couples kappa_k and kappa_{k-1} (kappa_{-1} is the fixed initial curvature)
      const double k_prev = k == 0 ? p.initial.curvature : x[var(k - 1, K)];
      const double r = L * (x[var(k, K)] - k_prev) / dt;
      const double ha = obj_factor * w.steering_rate_abs * smooth_abs(r, w.steering_rate_abs_eps).d2 * L * L / (dt * dt);
      h[tri(K, K)] += ha;
      if (k >= 1) {
        values[21 * (k - 1) + tri(K, K)] += ha;
        values[cross + 2 * (k - 1) + 1] -= ha;
      }
    }
    // constraint curvature
    const double psi = x[var(k, PSI)], v = x[var(k, V)], kap = x[var(k, K)];
    const double c = std::cos(psi), s = std::sin(psi);
    const double* lk = lambda + 7 * k;
    h[tri(PSI, PSI)] += lk[0] * dt * v * c + lk[1] * dt * v * s;
    h[tri(V, PSI)] += lk[0] * dt * s - lk[1] * dt * c;
    h[tri(K, V)] += -lk[2] * dt + lk[5] * 2.0 * v;
    h[tri(A, V)] += lk[4];
    h[tri(V, V)] += lk[5] * 2.0 * kap;
  }
  return true;
}

bool RefinerNlp::intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number, Ipopt::Number,
                                       Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                                       Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                                       Ipopt::IpoptCalculatedQuantities*) {
  iterations_ = iter;
  if (has_deadline_ && thread_cpu_s() > deadline_s_) {
    time_limit_hit_ = true;
    return false;
  }
  return true;
}

void RefinerNlp::set_time_limit(double seconds) {
  has_deadline_ = seconds > 0.0;
  time_limit_hit_ = false;
  deadline_s_ = thread_cpu_s() + seconds;
}

void RefinerNlp::finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                                   const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                                   const Ipopt::Number*, const Ipopt::Number* lambda, Ipopt::Number obj_value,
                                   const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) {
  status_ = status;
  solution_.assign(x, x + n);
  final_objective_ = obj_value;
  final_point_.x = solution_;
  final_point_.z_l.assign(z_L, z_L + n);
  final_point_.z_u.assign(z_U, z_U + n);
  final_point_.lambda.assign(lambda, lambda + m);
}

NlpPoint shifted_by_one_step(const NlpPoint& prev, int N, double dt_s) {
  const auto n = static_cast<std::size_t>(RefinerNlp::vars_for(N));
  const auto m = static_cast<std::size_t>(RefinerNlp::constraints_for(N));
  if (N < 2 || prev.x.size() != n || prev.z_l.size() != n || prev.z_u.size() != n || prev.lambda.size() != m) return {};
  NlpPoint out = prev;
  // states of steps 0..N-1 and inputs of steps 0..N-2 from the next step; the last inputs repeat
  const auto shift = [N](const std::vector<double>& in, std::vector<double>& o) {
    for (int k = 0; k < N; ++k) {
      const int last = k + 1 < N ? K : V;
      for (int q = X; q <= last; ++q) o[static_cast<std::size_t>(var(k, q))] = in[static_cast<std::size_t>(var(k + 1, q))];
    }
  };
  shift(prev.x, out.x);
  shift(prev.z_l, out.z_l);
  shift(prev.z_u, out.z_u);
  // the last state: one Euler step of the kinematic bicycle from the previous last state
  const auto at = [&](int k, int q) { return prev.x[static_cast<std::size_t>(var(k, q))]; };
  const double psi = at(N, PSI), v = at(N, V), a = at(N - 1, A), kap = at(N - 1, K);
  out.x[static_cast<std::size_t>(var(N, X))] = at(N, X) + dt_s * v * std::cos(psi);
  out.x[static_cast<std::size_t>(var(N, Y))] = at(N, Y) + dt_s * v * std::sin(psi);
  out.x[static_cast<std::size_t>(var(N, PSI))] = psi + dt_s * v * kap;
  out.x[static_cast<std::size_t>(var(N, V))] = std::max(0.0, v + dt_s * a);
  // constraint rows of step k from step k + 1; the last step's rows and the mean-speed row stay
  std::copy(prev.lambda.begin() + 7, prev.lambda.begin() + 7 * N, out.lambda.begin());
  return out;
}

}  // namespace uap::refiner
