# Default parameters of uap_risk (the same values as uap::risk::RiskParameters; every key optional).
risk:
  # Model make_risk_model(parameters) builds: sau, deterministic, ground_truth, wR, mlR, maxR,
  # calib, calib_sau, eu_only, avgR, eu_maxR, comprehensive_<wR|mlR|maxR>_<avgR|maxR>.
  model: comprehensive_wR_avgR
  # [m] ego/obstacle pairs whose footprints are farther apart than this are skipped (P = 0).
  # Tested conservatively on circumscribed circles, so no pair within the cut-off is skipped.
  cutoff_m: 5.0
  # [-] a Gaussian whose box mean +- tail_sigma * sigma (around its three centres) misses the ego's
  # bounding box is skipped; the mass lost is below Phi(-tail_sigma) (6e-16 at 8). Must be >= 3.
  tail_sigma: 8.0
  # [m] floor of each standard deviation in the ego rectangle frame, so singular covariances stay
  # integrable (a 1 mm blur).
  sigma_floor_m: 0.001
  # [m^2] a covariance with trace below 1e-12 m^2 (e.g. the EU-only fit of one member) is replaced
  # by diag(v, v), as ETP does.
  zero_covariance_m2: 0.1
  # [m^2] the constant Sigma of "risk (ground truth)" around the obstacles' real futures.
  ground_truth_covariance_m2: [[0.1, 0.0], [0.0, 0.1]]
  harm:
    # injury model of vehicle occupants: reduced_symmetric | reduced_asymmetric | ignore_angle
    model: reduced_symmetric
    # H of one collision from the two parties' injury probabilities: sum | max | ego | obstacle
    combination: sum
    # [kg] floor of the car-like mass regression -1333.5 + 526.9 (l w)^0.8 for tiny footprints
    min_obstacle_mass_kg: 50.0
  collision_check:
    # [-] CC_th1: a member fails when the weighted rate of its colliding mode means exceeds this
    cc_th1: 0.3
    # [-] CC_th2: an obstacle fails when the share of failed members exceeds this
    cc_th2: 0.5
    # ic | mc: the check of the EU (avgR, eu_maxR) and comprehensive models — the members' averaged
    # (integrated) mean trajectory, or every member's mean trajectory with the average rate
    eu_variant: mc
