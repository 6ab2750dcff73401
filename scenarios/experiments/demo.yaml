# The product's main job (ci/demo): the comprehensive method SAU&LAU&EU (avgR) against CV, non-UAP
# and SAU with both planners on the shipped default suite (60 generated scenarios, 15 of each kind),
# then case figures. `uap experiments scenarios/experiments/demo.yaml --out out/demo/experiments --jobs 2`.
# The paper's figures (its own benchmark, sampling planner) stand beside ours for reference.
experiments:
  bootstrap_samples: 1000
  bootstrap_seed: 2024
  suites:
    default: {scenarios: ../default, quick_count: 4}
  tables:
    - name: demo
      title: "Main job: comprehensive UAP against the baselines on the shipped default suite"
      suites: [default]
      planners: [sampling, refined]
      perceptions: [ideal]
      rows:
        - {label: "CV", method: cv, paper: {sr: 0.732, cr: 0.26, as: 5.498}}
        - {label: "non-UAP", method: non_uap, paper: {sr: 0.786, cr: 0.206, as: 5.554}}
        - {label: "SAU", method: sau, paper: {sr: 0.839, cr: 0.154, as: 5.656}}
        - {label: "SAU&LAU&EU (avgR)", method: sau_lau_eu_avgr, paper: {sr: 0.914, cr: 0.078, as: 5.816}}
  cases:
    - name: tjunction_sampling
      title: "T-junction left turn, sampling planner"
      suite: default
      scenario: ZAM_UAPTJunction-1_1_T-1
      methods: [cv, non_uap, sau, sau_lau_eu_avgr]
      planner: sampling
    - name: tjunction_refined
      title: "T-junction left turn, refined planner"
      suite: default
      scenario: ZAM_UAPTJunction-1_1_T-1
      methods: [cv, non_uap, sau, sau_lau_eu_avgr]
      planner: refined
    - name: only_comprehensive
      title: "Only SAU&LAU&EU reaches the goal"
      suite: default
      select: {succeeds: sau_lau_eu_avgr, fails: [cv, non_uap, sau]}
      methods: [cv, non_uap, sau, sau_lau_eu_avgr]
