# Defaults of uap::core::ReferencePathOptions (include/uap_core/reference_path.hpp).
# The C++ struct holds the same values; this file documents them and is what configs copy.
reference_path:
  # Spacing of the resampled centre line [m], > 0. The input polyline is resampled by arc length
  # to about this step (the last step is adjusted so the endpoint is kept exactly).
  resample_step_m: 0.5
  # Moving-average passes (3-point, equal weights) over the resampled interior points [count], >= 0.
  # The endpoints never move. Each pass shrinks a circle of radius r by about step^2 / (3 r^2)
  # relative, and flattens the curvature within a few steps of the ends.
  smoothing_passes: 3
