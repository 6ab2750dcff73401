"""UAP from Python: CommonRoad scenarios, risk cases, closed-loop runs and planning cycles.

    import uap
    sc = uap.read_scenario("../shared/scenarios/commonroad/DEU_Ffb-1_6_T-1.xml")
    result = uap.run(sc.path, "cv")              # as `uap run FILE --method cv --json`
    cycle = uap.Planner("cv").plan(sc)           # one planning cycle at the first step

Errors raise ValueError (bad input, with the message the CLI prints) or RuntimeError.
docs/python.md has the reference and a plotting example.
"""

import json as _json

from ._uap import Planner, Scenario, planner_types, read_scenario, run
from . import _uap

__all__ = ["Planner", "Scenario", "evaluate_case", "planner_types", "read_scenario", "run"]


def evaluate_case(case):
    """Every risk model and preliminary check on one risk case (a dict, the JSON schema of
    packages/uap_risk/README.md): the same dict as `uap risk CASE --json`."""
    if not isinstance(case, dict):
        raise TypeError("evaluate_case: a risk case is a dict (the JSON object of packages/uap_risk/README.md)")
    return _json.loads(_uap._evaluate_case_json(_json.dumps(case, allow_nan=True)))
