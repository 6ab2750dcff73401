"""The Python bindings against the CLI: the same scenario counts, risk reports, run outcomes and
error messages (UAP_BINARY: the `uap` binary; UAP_REPO_ROOT: the repository)."""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import uap

REPO = Path(os.environ.get("UAP_REPO_ROOT", Path(__file__).resolve().parents[3]))
UAP = os.environ.get("UAP_BINARY", "uap")
SHARED = REPO.parent / "shared" / "scenarios" / "commonroad"
REAL = SHARED / "DEU_Ffb-1_6_T-1.xml"
DEFAULT = REPO / "scenarios" / "default"
BAD = REPO / "packages" / "uap_tools" / "test" / "bad_inputs"
RISK_EXAMPLE = REPO / "packages" / "uap_risk" / "examples" / "oncoming_and_pedestrian.json"
TIMING = {"plan_ms_mean", "plan_ms_max"}


def cli(*args):
    out = subprocess.run([UAP, *map(str, args)], cwd=REPO, capture_output=True, text=True)
    return out.returncode, out.stdout, out.stderr


def a_default_scenario():
    files = sorted(f for f in DEFAULT.glob("*.xml") if not f.name.endswith(".solution.xml"))
    assert files, f"no scenarios in {DEFAULT}"
    return files[0]


needs_shared = pytest.mark.skipif(not REAL.exists(), reason=f"{REAL} not present (../shared beside the repository)")


@needs_shared
def test_reading_a_shared_scenario_gives_the_counts_of_uap_info():
    rc, out, err = cli("info", REAL, "--json")
    assert rc == 0, err
    info = json.loads(out)[0]
    sc = uap.read_scenario(str(REAL))
    assert sc.benchmark_id == info["id"]
    assert sc.version == info["version"]
    assert sc.dt == pytest.approx(info["dt"])
    assert len(sc.lanelets) == info["lanelets"]
    roles = [o["role"] for o in sc.obstacles]
    assert roles.count("dynamic") == info["dynamic_obstacles"]
    assert roles.count("static") == info["static_obstacles"]
    assert len(sc.planning_problems) == info["planning_problems"]


@needs_shared
def test_scenario_arrays_hold_the_files_numbers():
    sc = uap.read_scenario(str(REAL))
    lanelet = sc.lanelets[0]
    assert lanelet["left_bound"].ndim == 2 and lanelet["left_bound"].shape[1] == 2
    assert lanelet["left_bound"].shape == lanelet["right_bound"].shape
    obstacle = next(o for o in sc.obstacles if o["id"] == 203)
    states = obstacle["states"]
    assert states.shape[1] == 6
    # The file's initial state of obstacle 203: (67.0905, 13.9726), orientation -1.8662, 7.6999 m/s.
    assert states[0, :5] == pytest.approx([0, 67.0905, 13.9726, -1.8662, 7.6999])
    assert np.all(np.diff(states[:, 0]) == 1)  # one row per time step
    problem = sc.planning_problems[0]
    goal = problem["goals"][0]
    assert goal["time_step"] == (26, 26)
    assert goal["position"]["lanelets"] == [49594]


def test_evaluate_case_equals_the_cli_json():
    rc, out, err = cli("risk", RISK_EXAMPLE, "--json")
    assert rc == 0, err
    with open(RISK_EXAMPLE) as f:
        case = json.load(f)
    assert uap.evaluate_case(case) == json.loads(out)


def test_evaluate_case_names_the_bad_field():
    with open(RISK_EXAMPLE) as f:
        case = json.load(f)
    case["obstacles"][0]["prediction"]["members"][0]["modes"][0]["steps"][0]["cov"] = [[1, 2], [2, 1]]
    with pytest.raises(ValueError, match=r"obstacles\[0\]\.prediction\.members\[0\]\.modes\[0\]\.steps\[0\]\.cov"):
        uap.evaluate_case(case)


def outcome_without_timing(outcome):
    return {k: v for k, v in outcome.items() if k not in TIMING}


@pytest.mark.parametrize("method", ["cv", "oracle"])
def test_run_equals_uap_run_json(method):
    path = a_default_scenario()
    rc, out, err = cli("run", path, "--method", method, "--json")
    assert rc == 0, err
    lines = [json.loads(line) for line in out.splitlines() if line.strip()]
    cli_outcome = lines[-1]["outcome"]
    result = uap.run(str(path), method)
    assert outcome_without_timing(result["outcome"]) == outcome_without_timing(cli_outcome)
    trajectory = result["trajectory"]
    assert trajectory.shape == (len(lines) - 1, 7)  # one row per logged step
    cli_xy = np.array([[s["x"], s["y"]] for s in lines[:-1]])
    assert trajectory[:, 1:3] == pytest.approx(cli_xy, abs=1e-9)


def test_planner_plans_the_first_step_the_closed_loop_drives():
    path = a_default_scenario()
    sc = uap.read_scenario(str(path))
    planner = uap.Planner("cv")
    assert planner.planner == "sampling"
    cycle = planner.plan(sc)
    assert cycle["status"] in {"ok", "fallback", "emergency"}
    trajectory = cycle["trajectory"]
    assert trajectory.shape[1] == 7 and trajectory.shape[0] >= 2
    tiers = {c["tier"] for c in cycle["candidates"]}
    assert tiers <= {"valid", "collision_check_failed", "off_road", "infeasible"}
    assert len(cycle["candidates"]) > 100
    for c in cycle["candidates"][:5]:
        assert set(c["cost"]) == {"risk", "boundary", "target", "global_path", "goal", "total"}
    driven = uap.run(str(path), "cv")["trajectory"]
    # The closed loop executes the plan's second state: the same one.
    assert trajectory[1] == pytest.approx(driven[1], abs=1e-9)


def test_planner_with_a_given_ego_state_plans_from_it():
    sc = uap.read_scenario(str(a_default_scenario()))
    start = sc.planning_problems[0]["initial_state"]
    cycle = uap.Planner("cv").plan(sc, ego=[start["x"], start["y"], start["orientation"], 0.0])
    assert cycle["trajectory"][0, 4] == pytest.approx(0.0)  # from standstill
    with pytest.raises(ValueError, match="ego"):
        uap.Planner("cv").plan(sc, ego=[0.0, float("nan"), 0.0, 1.0])


def test_bad_scenario_raises_with_file_and_element():
    bad = BAD / "scenario" / "bad_missing_bound.xml"
    rc, _, err = cli("info", bad)
    assert rc == 2
    with pytest.raises(ValueError) as e:
        uap.read_scenario(str(bad))
    message = str(e.value)
    assert "bad_missing_bound.xml" in message
    assert "lanelet" in message
    assert message in err  # the CLI prints "uap info: <the same message>"


def test_unknown_method_and_planner_are_named():
    with pytest.raises(ValueError, match="unknown method 'no_such_method'"):
        uap.Planner("no_such_method")
    with pytest.raises(ValueError, match="planner 'nope' is not a registered planner type"):
        uap.Planner("cv", planner="nope")
    with pytest.raises(ValueError, match="no such file"):
        uap.run("/nonexistent.xml", "cv")
