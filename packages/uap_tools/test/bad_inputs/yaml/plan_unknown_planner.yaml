# A table with a planner type that does not exist.
experiments:
  suites:
    one: {scenarios: ../scenario/valid_minimal.xml}
  tables:
    - name: t
      suites: [one]
      planners: [nonsense]
      rows:
        - {label: CV, method: cv}
