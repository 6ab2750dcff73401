# bootstrap_samples must be a whole number.
experiments:
  bootstrap_samples: many
  suites:
    one: {scenarios: ../scenario/valid_minimal.xml}
  tables:
    - name: t
      suites: [one]
      rows:
        - {label: CV, method: cv}
