// RefinerNlp: the Ipopt TNLP of a RefinerProblem. Variables per step k: (x, y, yaw, v, a, kappa),
// the last step states only, then the mean speed v_bar; Euler kinematic-bicycle dynamics and
// v_bar = mean_k v_k as equality constraints; exact gradient, Jacobian and Hessian of the Lagrangian.
#pragma once

#include "uap_refiner/problem.hpp"

#include <coin/IpTNLP.hpp>

#include <utility>
#include <vector>

namespace uap::refiner {

/// A primal-dual point of a RefinerNlp (x, bound multipliers z_L / z_U, constraint multipliers).
struct NlpPoint {
  std::vector<double> x, z_l, z_u, lambda;
  [[nodiscard]] bool empty() const { return x.empty(); }
};

/// `previous` (a solution of an NLP with N steps, planned from t0) moved to start one step later:
/// step k takes step k + 1's values, the last state is one Euler step on from the previous last
/// one with its inputs held, the last inputs and constraint rows repeat. Empty when `previous` does
/// not have the sizes of N steps.
[[nodiscard]] NlpPoint shifted_by_one_step(const NlpPoint& previous, int N, double dt_s);

class RefinerNlp : public Ipopt::TNLP {
 public:
  explicit RefinerNlp(RefinerProblem problem);
  /// Replaces the problem (same N keeps the NLP's structure, so Ipopt can re-solve it with
  /// ReOptimizeTNLP) and clears the last results and the start point.
  void set_problem(RefinerProblem problem);
  /// Stops the solve (User_Requested_Stop, time_limit_hit()) at the first iteration that ends
  /// after the calling thread has used `seconds` of CPU time since this call; <= 0 disables.
  void set_time_limit(double seconds);
  [[nodiscard]] bool time_limit_hit() const { return time_limit_hit_; }

  // variable / constraint layout
  static constexpr int kVarsPerStep = 6;  // x, y, yaw, v, a, kappa
  [[nodiscard]] static constexpr int vars_for(int N) { return kVarsPerStep * N + 5; }
  [[nodiscard]] static constexpr int constraints_for(int N) { return 7 * N + 1; }
  [[nodiscard]] int num_vars() const { return vars_for(problem_.N); }
  [[nodiscard]] int num_constraints() const { return constraints_for(problem_.N); }
  /// Index of v_bar, the mean planned speed (the smooth mirror of the sampling planner's C_t).
  [[nodiscard]] int mean_speed_index() const { return kVarsPerStep * problem_.N + 4; }
  [[nodiscard]] const RefinerProblem& problem() const { return problem_; }

  /// Objective at a point (for tests and diagnostics).
  [[nodiscard]] double objective(const double* z) const;

  // results of the last solve
  [[nodiscard]] Ipopt::SolverReturn status() const { return status_; }
  [[nodiscard]] const std::vector<double>& solution() const { return solution_; }
  [[nodiscard]] double final_objective() const { return final_objective_; }
  [[nodiscard]] int iterations() const { return iterations_; }
  /// The last solve's primal-dual point (empty before one finished).
  [[nodiscard]] const NlpPoint& final_point() const { return final_point_; }
  /// The point the next solve starts from (x, and the multipliers when Ipopt asks for them with
  /// warm_start_init_point); cleared by set_problem. Ignored when its sizes do not fit.
  void set_start_point(NlpPoint point) { start_point_ = std::move(point); }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                          Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Index nele_jac,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor, Ipopt::Index m,
              const Ipopt::Number* lambda, bool new_lambda, Ipopt::Index nele_hess, Ipopt::Index* iRow,
              Ipopt::Index* jCol, Ipopt::Number* values) override;
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj_value,
                             Ipopt::Number inf_pr, Ipopt::Number inf_du, Ipopt::Number mu, Ipopt::Number d_norm,
                             Ipopt::Number regularization_size, Ipopt::Number alpha_du, Ipopt::Number alpha_pr,
                             Ipopt::Index ls_trials, const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number* z_L,
                         const Ipopt::Number* z_U, Ipopt::Index m, const Ipopt::Number* g,
                         const Ipopt::Number* lambda, Ipopt::Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;

 private:
  [[nodiscard]] int nnz_jac() const { return 21 * problem_.N + problem_.N + 1; }
  [[nodiscard]] int nnz_hess() const { return 21 * problem_.N + 10 + 2 * (problem_.N - 1) + 1; }

  RefinerProblem problem_;
  std::vector<std::vector<int>> risk_by_step_;  // indices into problem_.risk per step
  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
  std::vector<double> solution_;
  NlpPoint final_point_;
  NlpPoint start_point_;
  double final_objective_ = 0.0;
  int iterations_ = 0;
  double deadline_s_ = 0.0;  // thread CPU time
  bool has_deadline_ = false;
  bool time_limit_hit_ = false;
};

}  // namespace uap::refiner

#include <coin/IpIpoptApplication.hpp>

#include <mutex>

namespace uap::refiner {

/// An initialised Ipopt application with the refiner's options: built-in defaults (the values of
/// third_party_configs/ipopt/ipopt.opt), then `config.ipopt_options_file` when named, then
/// config.max_iter / max_cpu_time_s when > 0. Throws std::invalid_argument when the file cannot
/// be read or Ipopt rejects it.
[[nodiscard]] Ipopt::SmartPtr<Ipopt::IpoptApplication> make_ipopt_application(const RefinerConfig& config);

/// The process-wide lock every Ipopt solve holds (MUMPS in Ipopt 3.11 is not thread-safe).
[[nodiscard]] std::mutex& ipopt_mutex();

/// Ipopt's ApplicationReturnStatus by its enumerator name.
[[nodiscard]] const char* to_string(Ipopt::ApplicationReturnStatus status);

}  // namespace uap::refiner
