# A method whose sampling planner config has a misspelt key.
methods:
  cv:
    planner: sampling
    predictor: cv
    risk: sau
    planner_config: packages/uap_tools/test/bad_inputs/yaml/planner_config_unknown_key.yaml  # relative paths: the working directory, then the repository
