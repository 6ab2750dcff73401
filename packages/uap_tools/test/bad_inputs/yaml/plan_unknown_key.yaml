# A misspelt key in a table: `rowz` instead of `rows`.
experiments:
  suites:
    one: {scenarios: ../scenario/valid_minimal.xml}
  tables:
    - name: t
      suites: [one]
      rowz:
        - {label: CV, method: cv}
