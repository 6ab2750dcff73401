# The paper's planning experiments (Tables 2-7) as one plan: `uap experiments scenarios/experiments/paper.yaml --out DIR [--jobs N] [--shard i/n] [--quick]`.
# Format: docs/cli.md ("uap experiments"); methods: methods.yaml and docs/methods.md. The
# paper's figures (SR, CR, AS) stand beside ours for the generated suite. The Trajectron++ rows
# of Tables 1 and 2 use the CVAE baseline (`trajectron` model, docs/methods.md: how it differs).
# Table 1 is `uap eval-prediction`'s metrics of the shipped models; the case figures are
# `uap compare` runs.
experiments:
  # the paper's lattice (15 x 15 + 16, Algorithm 2) for every cell, not the product's default
  # goal_directed one (README "Lattice presets"), so that the tables show the paper's planner
  lattice: paper
  bootstrap_samples: 1000
  bootstrap_seed: 2024
  suites:
    # the paper-sized generated dataset of the prediction models (seed 1: their training data's
    # seed), its 400-scenario test split, which no model saw in training
    generated: {generate: {count: 2000, seed: 1}, split: test, quick_count: 2}
    # the real CommonRoad scenarios beside the repository (absent: skipped)
    real: {scenarios: ../../../shared/scenarios/commonroad, optional: true, quick_count: 1}
  tables:
    - name: table2
      title: "Table 2: comparison of different planning methods"
      suites: [generated, real]
      planners: [sampling, refined]
      perceptions: [ideal]
      rows:
        - {label: "CV", method: cv, paper: {sr: 0.732, cr: 0.26, as: 5.498}}
        - {label: "non-UAP", method: non_uap, paper: {sr: 0.786, cr: 0.206, as: 5.554}}
        - {label: "Trajectron++ (wR)", method: trajectron_wr, paper: {sr: 0.74, cr: 0.253, as: 5.556}}
        - {label: "Trajectron++ (mlR)", method: trajectron_mlr, paper: {sr: 0.734, cr: 0.258, as: 5.697}}
        - {label: "Trajectron++ (maxR)", method: trajectron_maxr, paper: {sr: 0.797, cr: 0.195, as: 5.6}}
        - {label: "SAU (SPT)", method: sau_spt, paper: {sr: 0.76, cr: 0.232, as: 5.464}}
        - {label: "SAU&LAU (SPT)(maxR)", method: sau_lau_spt_maxr, paper: {sr: 0.56, cr: 0.435, as: 5.257}}
        - {label: "SAU&LAU (WTA)(wR)", method: sau_lau_wta_wr, paper: {sr: 0.841, cr: 0.148, as: 5.688}}
        - {label: "SAU&LAU (WTA)(mlR)", method: sau_lau_wta_mlr, paper: {sr: 0.812, cr: 0.177, as: 5.604}}
        - {label: "SAU&LAU (WTA)(maxR)", method: sau_lau_wta_maxr, paper: {sr: 0.841, cr: 0.148, as: 5.695}}
        - {label: "SAU", method: sau, paper: {sr: 0.839, cr: 0.154, as: 5.656}}
        - {label: "LAU (maxR)", method: lau_maxr, paper: {sr: 0.839, cr: 0.154, as: 5.7}}
        - {label: "SAU&LAU (wR)", method: sau_lau_wr, paper: {sr: 0.852, cr: 0.141, as: 5.674}}
        - {label: "SAU&LAU (mlR)", method: sau_lau_mlr, paper: {sr: 0.849, cr: 0.143, as: 5.674}}
        - {label: "SAU&LAU (maxR)", method: sau_lau_maxr, paper: {sr: 0.867, cr: 0.125, as: 5.801}}
    - name: table3
      title: "Table 3: UAP strategies considering EU"
      suites: [generated, real]
      planners: [sampling]
      perceptions: [ideal]
      rows:
        - {label: "SAU", method: sau, paper: {sr: 0.839, cr: 0.154, as: 5.656}}
        - {label: "EU (calib.)", method: eu_calib, paper: {sr: 0.823, cr: 0.169, as: 5.62}}
        - {label: "EU (maxR)", method: eu_maxr, paper: {sr: 0.839, cr: 0.154, as: 5.645}}
        - {label: "SAU (calib.)", method: sau_calib, paper: {sr: 0.849, cr: 0.143, as: 5.654}}
        - {label: "SAU&EU (calib.)", method: sau_eu_calib, paper: {sr: 0.846, cr: 0.146, as: 5.652}}
        - {label: "SAU&EU (avgR)(ic.)", method: sau_eu_avgr_ic, paper: {sr: 0.859, cr: 0.133, as: 5.709}}
        - {label: "SAU&EU (maxR)(ic.)", method: sau_eu_maxr_ic, paper: {sr: 0.854, cr: 0.138, as: 5.738}}
        - {label: "SAU&EU (avgR)(mc.)", method: sau_eu_avgr_mc, paper: {sr: 0.875, cr: 0.117, as: 5.724}}
        - {label: "SAU&EU (maxR)(mc.)", method: sau_eu_maxr_mc, paper: {sr: 0.885, cr: 0.107, as: 5.754}}
    - name: table4
      title: "Table 4: EU with randomly shuffled data (w/o boot.)"
      suites: [generated, real]
      planners: [sampling]
      perceptions: [ideal]
      rows:
        - {label: "SAU&EU (calib.)(w/o boot.)", method: sau_eu_calib_noboot, paper: {sr: 0.841, cr: 0.151, as: 5.641}}
        - {label: "SAU&EU (avgR)(w/o boot.)", method: sau_eu_avgr_noboot, paper: {sr: 0.865, cr: 0.128, as: 5.743}}
        - {label: "SAU&EU (maxR)(w/o boot.)", method: sau_eu_maxr_noboot, paper: {sr: 0.87, cr: 0.122, as: 5.737}}
    - name: table5
      title: "Table 5: SAU&EU (maxR) with various M"
      suites: [generated, real]
      planners: [sampling]
      perceptions: [ideal]
      rows:
        - {label: "M=2", method: sau_eu_maxr_mc_m2, paper: {sr: 0.852, cr: 0.141, as: 5.688}}
        - {label: "M=3", method: sau_eu_maxr_mc_m3, paper: {sr: 0.859, cr: 0.133, as: 5.759}}
        - {label: "M=4", method: sau_eu_maxr_mc_m4, paper: {sr: 0.872, cr: 0.12, as: 5.732}}
        - {label: "M=5", method: sau_eu_maxr_mc_m5, paper: {sr: 0.885, cr: 0.107, as: 5.754}}
        - {label: "M=6", method: sau_eu_maxr_mc_m6, paper: {sr: 0.867, cr: 0.125, as: 5.731}}
        - {label: "M=7", method: sau_eu_maxr_mc_m7, paper: {sr: 0.875, cr: 0.117, as: 5.756}}
        - {label: "M=8", method: sau_eu_maxr_mc_m8, paper: {sr: 0.872, cr: 0.12, as: 5.77}}
        - {label: "M=9", method: sau_eu_maxr_mc_m9, paper: {sr: 0.883, cr: 0.109, as: 5.778}}
        - {label: "M=10", method: sau_eu_maxr_mc_m10, paper: {sr: 0.875, cr: 0.115, as: 5.782}}
    - name: table6
      title: "Table 6: UAP based on different types of uncertainties"
      suites: [generated, real]
      planners: [sampling, refined]
      perceptions: [ideal]
      rows:
        - {label: "SAU", method: sau, paper: {sr: 0.839, cr: 0.154, as: 5.656}}
        - {label: "SAU&LAU", method: sau_lau_maxr, paper: {sr: 0.867, cr: 0.125, as: 5.801}}
        - {label: "SAU&EU (avgR)", method: sau_eu_avgr_mc, paper: {sr: 0.875, cr: 0.117, as: 5.724}}
        - {label: "SAU&EU (maxR)", method: sau_eu_maxr_mc, paper: {sr: 0.885, cr: 0.107, as: 5.754}}
        - {label: "SAU&LAU&EU (avgR)", method: sau_lau_eu_avgr, paper: {sr: 0.914, cr: 0.078, as: 5.816}}
        - {label: "SAU&LAU&EU (maxR)", method: sau_lau_eu_maxr, paper: {sr: 0.909, cr: 0.083, as: 5.879}}
    - name: table7
      title: "Table 7: planning under perception limits"
      suites: [generated, real]
      planners: [sampling]
      perceptions: [occlusion, noise_0.01, noise_0.1, occlusion_noise_0.2]
      rows:
        - label: "non-UAP"
          method: non_uap
          paper: [{sr: 0.786, cr: 0.206, as: 5.559}, {sr: 0.802, cr: 0.19, as: 5.57}, {sr: 0.797, cr: 0.195, as: 5.598}, {sr: 0.766, cr: 0.227, as: 5.704}]
        - label: "SAU"
          method: sau
          paper: [{sr: 0.833, cr: 0.159, as: 5.657}, {sr: 0.846, cr: 0.146, as: 5.672}, {sr: 0.823, cr: 0.169, as: 5.707}, {sr: 0.797, cr: 0.195, as: 5.835}]
        - label: "SAU&LAU"
          method: sau_lau_maxr
          paper: [{sr: 0.857, cr: 0.135, as: 5.807}, {sr: 0.867, cr: 0.125, as: 5.807}, {sr: 0.844, cr: 0.148, as: 5.831}, {sr: 0.812, cr: 0.18, as: 6.011}]
        - label: "SAU&EU"
          method: sau_eu_maxr_mc
          paper: [{sr: 0.88, cr: 0.112, as: 5.756}, {sr: 0.867, cr: 0.125, as: 5.757}, {sr: 0.893, cr: 0.099, as: 5.765}, {sr: 0.865, cr: 0.128, as: 5.847}]
        - label: "SAU&LAU&EU"
          method: sau_lau_eu_avgr
          paper: [{sr: 0.911, cr: 0.081, as: 5.839}, {sr: 0.904, cr: 0.089, as: 5.819}, {sr: 0.883, cr: 0.109, as: 5.859}, {sr: 0.859, cr: 0.133, as: 5.974}]
  # Table 1: the shipped models' prediction metrics (uap eval-prediction) on both suites
  prediction:
    name: table1
    title: "Table 1: prediction metrics"
    models: [../../packages/uap_prediction/models/sau, ../../packages/uap_prediction/models/deterministic,
             ../../packages/uap_prediction/models/sau_spt, ../../packages/uap_prediction/models/sau_lau,
             ../../packages/uap_prediction/models/sau_lau_spt, ../../packages/uap_prediction/models/sau_lau_wta,
             ../../packages/uap_prediction/models/sau_eu, ../../packages/uap_prediction/models/sau_eu_noboot,
             ../../packages/uap_prediction/models/sau_lau_eu, ../../packages/uap_prediction/models/sau_lau_eu_noboot,
             ../../packages/uap_prediction/models/trajectron]
    suites:
      - {suite: generated, stride: 20}
      - {suite: real, stride: 10, max_samples_per_scenario: 200}
    paper:
      CV: {ade: 1.638, fde: 3.962}
      trajectron: {wade: 1.303, wfde: 3.624, wnll: -1.091, min_ade: 0.689, min_fde: 1.847, min_nll: -3.847}
      sau: {ade: 0.805, fde: 2.129, nll: -0.621}
      sau_lau: {wade: 0.834, wfde: 2.146, wnll: -0.364, min_ade: 0.745, min_fde: 1.715, min_nll: -0.439}
      sau_eu_noboot: {ade: 0.705, fde: 1.944, wade: 0.806, wfde: 2.154, wnll: -0.611, min_ade: 0.469, min_fde: 1.168, min_nll: -1.374}
      sau_eu: {ade: 0.665, fde: 1.805, wade: 0.789, wfde: 2.070, wnll: -0.044, min_ade: 0.431, min_fde: 0.984, min_nll: -1.594}
  # The paper's case figures (Figs. 7-10): speed, risk (ground truth) and risk (prediction) over
  # time and the driven paths. The named scenarios are the first of the test split of each kind:
  # an intersection whose goal lies 90 degrees left of the start heading, one 90 degrees right, a
  # T-junction turn with vehicles in the ego's lane ahead and behind at the start.
  cases:
    - name: left_turn
      title: "Intersection, left turn"
      suite: generated
      scenario: ZAM_UAPIntersection-24_1_T-1
      methods: [cv, non_uap, sau, sau_lau_maxr, sau_eu_maxr_mc, sau_lau_eu_avgr]
    - name: right_turn
      title: "Intersection, right turn"
      suite: generated
      scenario: ZAM_UAPIntersection-16_1_T-1
      methods: [cv, non_uap, sau, sau_lau_maxr, sau_eu_maxr_mc, sau_lau_eu_avgr]
    - name: t_junction_ahead_behind
      title: "T-junction, vehicles ahead and behind"
      suite: generated
      scenario: ZAM_UAPTJunction-108_1_T-1
      methods: [cv, non_uap, sau, sau_lau_maxr, sau_eu_maxr_mc, sau_lau_eu_avgr]
    - name: only_comprehensive
      title: "Only SAU&LAU&EU reaches the goal"
      suite: generated
      select: {succeeds: sau_lau_eu_avgr, fails: [cv, non_uap, sau, sau_lau_maxr, sau_eu_maxr_mc]}
      methods: [cv, non_uap, sau, sau_lau_maxr, sau_eu_maxr_mc, sau_lau_eu_avgr]
    - name: only_comprehensive_real
      title: "Only SAU&LAU&EU reaches the goal (real scenarios)"
      suite: real
      select: {succeeds: sau_lau_eu_avgr, fails: [cv, non_uap, sau, sau_lau_maxr, sau_eu_maxr_mc]}
      methods: [cv, non_uap, sau, sau_lau_maxr, sau_eu_maxr_mc, sau_lau_eu_avgr]
    # the same under perception noise 0.1 (Table 7's third preset), where the generated suite is no
    # longer at its ceiling: selected from the Table 7 cells (CV has none there; it runs beside)
    - name: only_comprehensive_noise
      title: "Of the network methods only SAU&LAU&EU reaches the goal (perception noise 0.1)"
      suite: generated
      perception: noise_0.1
      select: {succeeds: sau_lau_eu_avgr, fails: [non_uap, sau, sau_lau_maxr, sau_eu_maxr_mc]}
      methods: [cv, non_uap, sau, sau_lau_maxr, sau_eu_maxr_mc, sau_lau_eu_avgr]
    # where uncertainty-aware planning helps at all: the comprehensive method reaches the goal and CV does not
    - name: comprehensive_not_cv
      title: "SAU&LAU&EU reaches the goal, CV does not"
      suite: generated
      select: {succeeds: sau_lau_eu_avgr, fails: [cv]}
      methods: [cv, non_uap, sau, sau_lau_maxr, sau_eu_maxr_mc, sau_lau_eu_avgr]
    - name: comprehensive_not_cv_real
      title: "SAU&LAU&EU reaches the goal, CV does not (real scenarios)"
      suite: real
      select: {succeeds: sau_lau_eu_avgr, fails: [cv]}
      methods: [cv, non_uap, sau, sau_lau_maxr, sau_eu_maxr_mc, sau_lau_eu_avgr]
