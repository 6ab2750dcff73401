# Unbalanced flow sequence: not YAML.
experiments:
  suites: {one: {scenarios: [../scenario/valid_minimal.xml}
