#!/usr/bin/env python3
"""How far a method's steering is above the least a path with its own peak steering allows.

Runs `uap run --json` for every scenario listed in TURNS (one path per line) and, from the driven
states, the steering angle delta_k = atan(L * dyaw_k / ds_k). A path that goes from its start
steering to its peak |delta| and back to its end steering changes the steering angle by at least
|peak - start| + |peak - end| in total; the evaluation's mean |steering rate| is that total change
divided by the duration. Prints the sum over the scenarios of the total change and of that bound.

  packages/uap_refiner/scripts/steering_bound.py TURNS METHOD [--methods FILE]   (uap on PATH)
"""
import json
import math
import subprocess
import sys

L = 2.579  # wheelbase of the default vehicle [m] (core::VehicleParameters)


def steering(states):
    out = []
    for a, b in zip(states, states[1:]):
        ds = math.hypot(b["x"] - a["x"], b["y"] - a["y"])
        dyaw = (b["yaw"] - a["yaw"] + math.pi) % (2 * math.pi) - math.pi
        out.append(math.atan(L * dyaw / ds) if ds > 1e-6 else 0.0)
    return out


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    turns, method, extra = sys.argv[1], sys.argv[2], sys.argv[3:]
    total = bound = 0.0
    n = 0
    for path in open(turns).read().split():
        run = subprocess.run(["uap", "run", path, "--method", method, "--json", *extra],
                             capture_output=True, text=True, check=True)
        states = [json.loads(l) for l in run.stdout.splitlines() if l.startswith('{"a"')]
        d = steering(states)
        if len(d) < 2:
            continue
        peak = max(d, key=abs)
        total += sum(abs(y - x) for x, y in zip(d, d[1:]))
        bound += abs(peak - d[0]) + abs(peak - d[-1])
        n += 1
    print(f"{method}: {n} runs, total steering change {total:.3f} rad, "
          f"least with the same peaks {bound:.3f} rad, ratio {total / bound:.3f}")


if __name__ == "__main__":
    main()
