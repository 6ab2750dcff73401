// The traffic simulation's shared state: the vehicle record (`Veh`), the IDM law both road families
// follow, and `TrafficState`, which owns the vehicles and their tracks: adding a vehicle, integrating
// it one step (with SAU: acceleration noise, AR(1) lateral offset), desired-speed episodes (LAU) and
// recording the poses.
#pragma once

#include "gen_internal.hpp"

#include <vector>

namespace uap::generator::gen {

inline constexpr double kDt = 0.1;
inline constexpr int kNone = -99;

struct Idm {
  double T = 1.5, s0 = 2.0, a = 1.5, b = 2.0;
};

double idm_accel(const Idm& p, double v, double v0, double gap, double dv, bool has_leader);

enum class Rare { none, hard_brake, late_cut_in, stop_and_go };

struct Veh {
  int id = -1;
  int track = -1;
  bool witness = false;
  bool alive = true;
  double len = 4.5, wid = 1.8;
  Idm idm;
  double v0 = 10.0;
  double s = 0.0, v = 0.0, a = 0.0, a_next = 0.0;
  double jitter = 0.0;
  // parallel roads
  int lane = 0, target = kNone;
  double lc_t = 0.0, lc_T = 4.0;
  int desired_lane = kNone;
  // junctions
  int route = -1;
  bool holds = false;
  bool violator = false;        ///< takes the junction though the witness holds a conflicting connector
  double violation_margin = 0.0;  ///< [m] drawn when it became a violator
  bool violated = false;        ///< has gone (the witness: has yielded to a violator)
  bool turns_across = false;    ///< a violator that keeps its speed to its stop line and turns (turn_across_*)
  // parallel-road conflict: cuts into the witness's gap and brakes in [brake_from, brake_until)
  int gap_cut_brake_from = -1;
  int gap_cut_brake_until = -1;
  // rare behaviour
  Rare rare = Rare::none;
  int rare_step = -1;
  int rare_phase = 0;
  int rare_until = -1;
  double stop_at = -1.0;
  int cycles = 0;
};

struct Leader {
  bool found = false;
  double gap = 1e9;
  double v = 0.0;
  int idx = -1;
};

struct VehicleClass {
  core::ObstacleType type;
  double len, wid;
};

/// Where a vehicle is across a parallel road: its lane's centre, blended into the target lane while
/// it changes lanes, plus its lateral noise.
double parallel_lateral(const ParallelRoad& r, const Veh& v);

/// The vehicles of one simulation and what is recorded of them.
struct TrafficState {
  TrafficState(const Road& r, ScenarioKind k, const GeneratorConfig& cfg, Rng& g, int n)
      : road(r), kind(k), c(cfg), rng(g), steps(n) {}

  /// Adds `v` with the size of `cls` and a new track spawned at step `k` (EU: may draw a rare
  /// behaviour); returns its index in `veh`.
  int add_vehicle(Veh v, const VehicleClass& cls, int k);
  Idm random_idm(bool truck);
  /// Records a rare behaviour of `v` starting at step `k` on its track.
  void flag(Veh& v, const char* what, int k);
  /// Records an interaction with the witness (ordinary traffic, not held out) on `v`'s track.
  void flag_conflict(Veh& v, const char* what, int k);
  /// SAU: acceleration noise.
  double noise();
  /// One step with `a_next`; `stretch` maps speed to reference arc length (parallel roads).
  void integrate(Veh& v, double stretch);
  /// LAU: now and then a vehicle picks a new desired speed (brakes or accelerates).
  void speed_episode(Veh& v);
  /// Appends every living vehicle's pose, speed and acceleration to its track.
  void record(int k);

  const Road& road;
  ScenarioKind kind;
  const GeneratorConfig& c;
  Rng& rng;
  int steps;
  Traffic out;
  std::vector<Veh> veh;
  int next_id = 1000;
  /// Parallel roads: the step from which a vehicle cuts into the witness's gap (drawn with the
  /// initial traffic); -1 for none (GeneratorConfig::gap_cut_in_probability).
  int gap_cut_step = -1;
};

}  // namespace uap::generator::gen
