# Methods of the refiner weight trials (issue 6; packages/uap_refiner/scripts/weight_trials.sh):
# CV with the sampling planner, the refined planner with the default weights, and one variant each.
methods:
  cv_sampling: {planner: sampling, predictor: cv, risk: sau}
  cv_refined: {planner: refined, predictor: cv, risk: sau}
  cv_refined_curvature_0.5: {planner: refined, predictor: cv, risk: sau, refiner_config: packages/uap_refiner/config/trials/curvature_0.5.yaml}
  cv_refined_curvature_2_lateral_0.05: {planner: refined, predictor: cv, risk: sau, refiner_config: packages/uap_refiner/config/trials/curvature_2_lateral_0.05.yaml}
  cv_refined_lateral_0.05_heading_0.5: {planner: refined, predictor: cv, risk: sau, refiner_config: packages/uap_refiner/config/trials/lateral_0.05_heading_0.5.yaml}
  cv_refined_steering_rate_80: {planner: refined, predictor: cv, risk: sau, refiner_config: packages/uap_refiner/config/trials/steering_rate_80.yaml}
  cv_refined_comparison_steer_500_jerk_5: {planner: refined, predictor: cv, risk: sau, refiner_config: packages/uap_refiner/config/trials/comparison_steer_500_jerk_5.yaml}
  cv_refined_comparison_steer_2000_jerk_10: {planner: refined, predictor: cv, risk: sau, refiner_config: packages/uap_refiner/config/trials/comparison_steer_2000_jerk_10.yaml}
  cv_refined_cut_lat0.02_head0_curv2: {planner: refined, predictor: cv, risk: sau, refiner_config: packages/uap_refiner/config/trials/cut_lat0.02_head0_curv2.yaml}
  cv_refined_abs2: {planner: refined, predictor: cv, risk: sau, refiner_config: packages/uap_refiner/config/trials/abs2.yaml}
  cv_refined_abs10: {planner: refined, predictor: cv, risk: sau, refiner_config: packages/uap_refiner/config/trials/abs10.yaml}
  cv_refined_abs10_cmp: {planner: refined, predictor: cv, risk: sau, refiner_config: packages/uap_refiner/config/trials/abs10_cmp.yaml}
  cv_refined_abs30_sq5_cmp: {planner: refined, predictor: cv, risk: sau, refiner_config: packages/uap_refiner/config/trials/abs30_sq5_cmp.yaml}
  cv_refined_cut_abs10_cmp: {planner: refined, predictor: cv, risk: sau, refiner_config: packages/uap_refiner/config/trials/cut_abs10_cmp.yaml}
  cv_refined_abs30_eps0.1_sq5_cmp: {planner: refined, predictor: cv, risk: sau, refiner_config: packages/uap_refiner/config/trials/abs30_eps0.1_sq5_cmp.yaml}
  cv_refined_abs10_eps0.1_cmp: {planner: refined, predictor: cv, risk: sau, refiner_config: packages/uap_refiner/config/trials/abs10_eps0.1_cmp.yaml}
