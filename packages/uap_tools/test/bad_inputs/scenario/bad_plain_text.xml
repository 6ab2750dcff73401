Scenario notes, not a scenario:
the T-junction with the parked van, 40 m ahead.
