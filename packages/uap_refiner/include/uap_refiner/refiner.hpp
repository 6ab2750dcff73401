// Refiner: refines a warm-start trajectory (the sampling planner's selection) with Ipopt; returns
// the refined trajectory only when Ipopt converged, else the warm start with the fallback reason.
#pragma once

#include "uap_core/planner.hpp"
#include "uap_refiner/config.hpp"
#include "uap_refiner/problem.hpp"

#include <memory>
#include <string>

namespace uap::refiner {

struct RefineResult {
  core::Trajectory trajectory;  ///< refined (accepted) or the warm start unchanged (fallback)
  bool accepted = false;
  std::string reason;           ///< "" when accepted; "nlp_failed" or "cpu_limit" otherwise
  std::string ipopt_status;     ///< Ipopt's ApplicationReturnStatus by name (e.g. "Solve_Succeeded")
  int iterations = 0;
  bool warm_started = false;    ///< started from the previous solution (RefinerConfig::warm_start_previous)
  double solve_ms = 0.0;        ///< wall time of build + solve
  double objective = 0.0;       ///< final NLP objective (when Ipopt returned one)
};

class Refiner {
 public:
  /// Throws std::invalid_argument when the Ipopt options file is named but cannot be read.
  explicit Refiner(RefinerConfig config = {});

  [[nodiscard]] const RefinerConfig& config() const { return config_; }

  /// Refines `warm_start` (states[0] ~ ctx.ego, step dt) towards `desired_speed_mps`. Uses
  /// ctx.ego, ctx.vehicle, ctx.reference (required), ctx.drivable and ctx.predictions (optional).
  /// `corridor` (N + 1 lateral intervals, entry 0 unused) replaces the corridor of the config when
  /// given; `lateral_target` (d at arc length s) is what the lateral cost tracks (else 0).
  /// Returned states carry the inputs that led to them (state k: a and kappa of step k - 1).
  /// Thread-safe: solves are serialised by a process-wide mutex (MUMPS in Ipopt 3.11 is not).
  [[nodiscard]] RefineResult refine(const core::PlanningContext& ctx, const core::Trajectory& warm_start,
                                    double desired_speed_mps, const Corridor* corridor = nullptr,
                                    const LateralTarget& lateral_target = {}) const;

  /// Solves a prepared problem (the part of refine() after build_problem); `warm_start` is what a
  /// fallback returns.
  [[nodiscard]] RefineResult solve(const RefinerProblem& problem, const core::Trajectory& warm_start) const;

 private:
  struct Solver;  // the Ipopt application, created once (registering Ipopt's options costs ms)
  RefinerConfig config_;
  std::shared_ptr<Solver> solver_;
};

}  // namespace uap::refiner
