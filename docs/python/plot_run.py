"""Plot a closed-loop run from Python: the map, the obstacles' recorded paths, the ego's driven
path coloured by speed, and speed over time for two methods.

    source install/setup.bash
    /usr/bin/python3 docs/python/plot_run.py [SCENARIO] [OUT.png]
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import uap

path = sys.argv[1] if len(sys.argv) > 1 else "../shared/scenarios/commonroad/DEU_Ffb-1_6_T-1.xml"
out = sys.argv[2] if len(sys.argv) > 2 else "docs/python/plot_run.png"

sc = uap.read_scenario(path)
runs = {m: uap.run(path, m) for m in ("cv", "oracle")}

fig, (ax, ax_v) = plt.subplots(1, 2, figsize=(11, 4.5), gridspec_kw={"width_ratios": [1.3, 1]})
for lanelet in sc.lanelets:
    for bound in (lanelet["left_bound"], lanelet["right_bound"]):
        ax.plot(bound[:, 0], bound[:, 1], color="0.6", lw=0.7)
for o in sc.obstacles:
    s = o["states"]
    ax.plot(s[:, 1], s[:, 2], color="tab:blue", lw=1, alpha=0.6)
    ax.plot(s[0, 1], s[0, 2], "s", color="tab:blue", ms=4)
styles = {"cv": dict(color="tab:red", ls="-"), "oracle": dict(color="black", ls="--")}
for method, r in runs.items():
    t = r["trajectory"]  # columns: t_s, x, y, yaw, v, a, curvature
    o = r["outcome"]
    label = f"{method}: {o['outcome']} at step {o['outcome_step']}"
    ax.plot(t[:, 1], t[:, 2], lw=2, label=label, **styles[method])
    ax_v.plot(t[:, 0], t[:, 4], lw=2, label=method, **styles[method])
start = sc.planning_problems[0]["initial_state"]
ax.plot(start["x"], start["y"], "o", color="tab:red", ms=6, label="ego start")
ax.set_aspect("equal")
pad = 40
ax.set_xlim(start["x"] - pad, start["x"] + 2 * pad)
ax.set_ylim(start["y"] - pad, start["y"] + pad)
ax.set_xlabel("x [m]")
ax.set_ylabel("y [m]")
ax.set_title(f"{sc.benchmark_id}: driven paths (blue: recorded traffic)")
ax.legend(loc="lower left", fontsize=8)
ax_v.set_xlabel("time [s]")
ax_v.set_ylabel("speed [m/s]")
ax_v.set_title("ego speed")
ax_v.grid(alpha=0.3)
ax_v.legend(fontsize=8)
fig.tight_layout()
fig.savefig(out, dpi=110)
print(f"wrote {out}")
for method, r in runs.items():
    print(method, r["outcome"]["outcome"], "mean speed", round(r["outcome"]["mean_speed_mps"], 2), "m/s")
