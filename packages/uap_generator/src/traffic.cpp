// The generator's traffic simulation, driven step by step: the witness and the initial traffic
// placed, then per step the poses recorded, the traffic stepped (parallel roads or junction), the
// inflow spawned; and the tracks' headings. What each part does lives in traffic_state,
// idm_mobil, junction, rare_behaviours and traffic_placement.
#include "gen_internal.hpp"

#include "idm_mobil.hpp"
#include "junction.hpp"
#include "traffic_placement.hpp"
#include "traffic_state.hpp"

namespace uap::generator::gen {

Traffic simulate(const Road& road, ScenarioKind kind, const GeneratorConfig& c, Rng& rng, int steps) {
  TrafficState st(road, kind, c, rng, steps);
  ParallelTraffic parallel(st);
  JunctionTraffic junction(st);
  TrafficPlacement placement(st, parallel);
  placement.place_witness();
  if (st.out.witness >= 0) {
    if (road.is_junction) placement.place_junction_traffic();
    else placement.place_parallel_traffic();
    for (int k = 0; k < steps; ++k) {
      st.record(k);
      if (k + 1 == steps) break;
      if (road.is_junction) junction.step(k);
      else parallel.step(k);
      placement.spawn(k + 1);
    }
    st.out.steps = steps;
  }
  Traffic t = st.out;
  for (auto& tr : t.tracks) finish_yaw(tr);
  return t;
}

void finish_yaw(Track& t) {
  const std::size_t n = t.pos.size();
  t.yaw.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = t.pos[i > 0 ? i - 1 : i];
    const Vec2 b = t.pos[i + 1 < n ? i + 1 : i];
    const Vec2 d = b - a;
    // Below ~2.5 m/s the lateral noise would dominate the direction of motion: use the path's heading.
    t.yaw[i] = d.norm() > 0.5 ? std::atan2(d.y(), d.x()) : t.path_heading[i];
  }
  for (std::size_t i = 0; i < n; ++i) t.yaw[i] = core::wrap_angle(t.yaw[i]);
}

}  // namespace uap::generator::gen
