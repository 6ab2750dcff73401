# Methods by name (DESIGN §3): one entry = one row of the paper's tables. `uap run/evaluate --method NAME`.
# Keys of an entry:
#   planner        planner type, resolved through uap_sim's planner registry (`--planner` overrides
#                  it unless planner_fixed is true). Registered: sampling, refined, solution_replay.
#   planner_fixed  true when the method brings its own planner and ignores --planner [false]
#   predictor      predictor type: none (an empty PredictionSet), cv, oracle, network [none]
#   model          (predictor network) the trained model folder, relative to the repository root,
#                  e.g. packages/uap_prediction/models/sau or .../sau_lau_eu (a deep ensemble)
#   members        (predictor network) use only the first M members of an ensemble [all]
#   covariance     (predictor network) predicted, or fixed: every covariance replaced by the
#                  deterministic diag(0.1, 0.1) m^2 (the "LAU only" / "EU only" rows) [predicted]
#   risk           risk-model type: none, or a uap_risk model name (sau, deterministic, ground_truth,
#                  wR, mlR, maxR, calib, calib_sau, eu_only, avgR, eu_maxR, comprehensive_<ale>_<epi>) [none]
#   planner_config / risk_config   YAML files (relative to the repository root) replacing the
#                  packages' defaults (packages/uap_sampling_planner/config, packages/uap_risk/config)
#   oracle_variance_m2   the oracle's fixed variance per axis [0.01]
#   description    free text
# Any other scalar key is passed to the factories as a parameter.
methods:
  witness:
    planner: solution_replay
    planner_fixed: true
    predictor: none
    risk: none
    description: >-
      Replays the witness ego's trajectory from the CommonRoad solution file written beside a
      generated scenario (<id>.solution.xml). Generated scenarios only; the upper bound that checks
      the generator, the goal check and the collision check together (SR = 1 by construction).
  cv:
    planner: sampling
    predictor: cv
    risk: sau
    description: >-
      The paper's CV row: constant-velocity prediction with the fixed covariance diag(0.1, 0.1) m^2
      (deterministic, DESIGN §3), SAU risk (eq. 5), the sampling planner (Algorithm 2).
  oracle:
    planner: sampling
    predictor: oracle
    risk: sau
    description: >-
      Not in the paper: the obstacles' true futures (from the recording) with a small covariance
      diag(0.01, 0.01) m^2, SAU risk, the sampling planner. An upper bound that isolates planner
      failures from prediction failures.
  # ---- the paper's rows (Tables 2-7); models under packages/uap_prediction/models, risk models
  # ---- of uap_risk; docs/methods.md gives the paper's words behind each decision
  non_uap:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/deterministic
    risk: deterministic
    description: >-
      "non-UAP: planning is based solely on the predicted deterministic trajectory": the network's
      deterministic head (means only), the fixed covariance diag(0.1, 0.1) m^2, eq. 5.
  sau_spt:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_spt
    risk: sau
    description: SAU (SPT) — the SAU network trained with the NLL only (single-phase), eq. 5.
  sau_lau_spt_maxr:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_lau_spt
    risk: maxR
    description: SAU&LAU (SPT)(maxR) — K = 4 modes trained single-phase, the worst mode (eq. 10).
  sau_lau_wta_wr:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_lau_wta
    risk: wR
    description: SAU&LAU (WTA)(wR) — K = 4 modes trained winner-takes-all, weighted risk (eq. 8).
  sau_lau_wta_mlr:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_lau_wta
    risk: mlR
    description: SAU&LAU (WTA)(mlR) — the most likely mode's risk (eq. 9).
  sau_lau_wta_maxr:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_lau_wta
    risk: maxR
    description: SAU&LAU (WTA)(maxR) — the worst mode's risk (eq. 10).
  sau:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau
    risk: sau
    description: SAU — one Gaussian per step (two-phase training), eq. 5.
  lau_maxr:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_lau
    covariance: fixed
    risk: maxR
    description: >-
      LAU (maxR), "the CVaR-based risk model from MARC": the SAU&LAU network's K modes and weights
      with the SAU spread replaced by the fixed covariance diag(0.1, 0.1) m^2, the worst mode.
  trajectron_wr:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/trajectron
    risk: wR
    description: >-
      Trajectron++ (wR): the CVAE baseline (discrete latent of 8 values, the 4 likeliest under the
      prior as modes; docs/methods.md), weighted risk (eq. 8).
  trajectron_mlr:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/trajectron
    risk: mlR
    description: Trajectron++ (mlR) — the CVAE baseline, the most likely mode (eq. 9).
  trajectron_maxr:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/trajectron
    risk: maxR
    description: Trajectron++ (maxR) — the CVAE baseline, the worst mode (eq. 10).
  sau_lau_wr:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_lau
    risk: wR
    description: SAU&LAU (wR) — K = 4 modes, two-phase training, weighted risk (eq. 8).
  sau_lau_mlr:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_lau
    risk: mlR
    description: SAU&LAU (mlR) — the most likely mode (eq. 9).
  sau_lau_maxr:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_lau
    risk: maxR
    description: SAU&LAU (maxR) — the worst mode (eq. 10).
  eu_calib:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_eu
    members: 5
    risk: eu_only
    description: >-
      EU (calib.): the mixture mean of M = 5 bootstrap SAU members with the spread of their means only (the SAU spread ignored), eq. 5.
  eu_maxr:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_eu
    members: 5
    covariance: fixed
    risk: eu_maxR
    description: >-
      EU (maxR): the M = 5 members' means with the fixed covariance diag(0.1, 0.1) m^2 (no SAU), the worst member (g_epi = max).
  sau_calib:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_eu
    members: 5
    risk: calib_sau
    description: >-
      SAU (calib.): "the AU calibrated through deep ensemble": mixture mean and mean covariance of M = 5 members (eq. 12, 15).
  sau_eu_calib:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_eu
    members: 5
    risk: calib
    description: >-
      SAU&EU (calib.): "the total uncertainty calibrated": moment matching of the M = 5 members (eq. 12-14).
  sau_eu_avgr_ic:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_eu
    members: 5
    risk_config: scenarios/experiments/risk_eu_ic.yaml
    risk: avgR
    description: >-
      SAU&EU (avgR)(ic.): mean risk over M = 5 members, preliminary check on the calibrated mean trajectory.
  sau_eu_maxr_ic:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_eu
    members: 5
    risk_config: scenarios/experiments/risk_eu_ic.yaml
    risk: eu_maxR
    description: >-
      SAU&EU (maxR)(ic.): worst member of M = 5, preliminary check on the calibrated mean trajectory.
  sau_eu_avgr_mc:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_eu
    members: 5
    risk: avgR
    description: >-
      SAU&EU (avgR)(mc.): mean risk over M = 5 members, every member's trajectory in the preliminary check.
  sau_eu_maxr_mc:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_eu
    members: 5
    risk: eu_maxR
    description: >-
      SAU&EU (maxR)(mc.): worst member of M = 5, every member's trajectory in the preliminary check.
  sau_eu_calib_noboot:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_eu_noboot
    risk: calib
    description: >-
      SAU&EU (calib.)(w/o boot.): as sau_eu_calib with 5 members trained on shuffled, not bootstrapped, data.
  sau_eu_avgr_noboot:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_eu_noboot
    risk: avgR
    description: >-
      SAU&EU (avgR)(w/o boot.): as sau_eu_avgr_mc with the 5 shuffled members.
  sau_eu_maxr_noboot:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_eu_noboot
    risk: eu_maxR
    description: >-
      SAU&EU (maxR)(w/o boot.): as sau_eu_maxr_mc with the 5 shuffled members.
  sau_eu_maxr_mc_m2:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_eu
    members: 2
    risk: eu_maxR
    description: >-
      Table 5, M = 2: SAU&EU (maxR)(mc.) with the first 2 bootstrap members.
  sau_eu_maxr_mc_m3:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_eu
    members: 3
    risk: eu_maxR
    description: >-
      Table 5, M = 3: SAU&EU (maxR)(mc.) with the first 3 bootstrap members.
  sau_eu_maxr_mc_m4:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_eu
    members: 4
    risk: eu_maxR
    description: >-
      Table 5, M = 4: SAU&EU (maxR)(mc.) with the first 4 bootstrap members.
  sau_eu_maxr_mc_m5:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_eu
    members: 5
    risk: eu_maxR
    description: >-
      Table 5, M = 5: SAU&EU (maxR)(mc.) with the first 5 bootstrap members.
  sau_eu_maxr_mc_m6:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_eu
    members: 6
    risk: eu_maxR
    description: >-
      Table 5, M = 6: SAU&EU (maxR)(mc.) with the first 6 bootstrap members.
  sau_eu_maxr_mc_m7:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_eu
    members: 7
    risk: eu_maxR
    description: >-
      Table 5, M = 7: SAU&EU (maxR)(mc.) with the first 7 bootstrap members.
  sau_eu_maxr_mc_m8:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_eu
    members: 8
    risk: eu_maxR
    description: >-
      Table 5, M = 8: SAU&EU (maxR)(mc.) with the first 8 bootstrap members.
  sau_eu_maxr_mc_m9:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_eu
    members: 9
    risk: eu_maxR
    description: >-
      Table 5, M = 9: SAU&EU (maxR)(mc.) with the first 9 bootstrap members.
  sau_eu_maxr_mc_m10:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_eu
    members: 10
    risk: eu_maxR
    description: >-
      Table 5, M = 10: SAU&EU (maxR)(mc.) with the first 10 bootstrap members.
  sau_lau_eu_avgr:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_lau_eu
    members: 5
    risk: comprehensive_maxR_avgR
    description: >-
      SAU&LAU&EU (avgR): the comprehensive risk (eq. 16), maxR over the K = 4 modes, mean over M = 5 bootstrap members, mc. check.
  sau_lau_eu_maxr:
    planner: sampling
    predictor: network
    model: packages/uap_prediction/models/sau_lau_eu
    members: 5
    risk: comprehensive_maxR_maxR
    description: >-
      SAU&LAU&EU (maxR): the comprehensive risk, maxR over modes, max over M = 5 members, mc. check.
