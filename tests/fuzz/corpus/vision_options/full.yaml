%YAML:1.0
---
image_width_px: 320
image_height_px: 240
min_zoom: 1
max_zoom: 10
vote_cell_px: 10
vote_window_cells: 3
hypothesis_strongest_fraction: 0.5
hypothesis_frame_weight: 1
rfch:
  fields:
    normalized_colour: 1
    intensity: true
    intensity_weight: 0.4
    gradient_magnitude: 1
    laplacian: 0
    scales_px: [1.5, 3]
    derivative_weight: 1
  clusters: 80
  kmeans_attempts: 3
  kmeans_iterations: 20
  max_training_samples: 20000
  rejection_quantile: 0.95
  rejection_factor: 1.5
  training_scales: [1, 0.5]
  training_gains: [1, 0.8]
  best_training_scale: 1
  scale_mass_tolerance: 3
  background_weight: 8
  frame_background_weight: 0
  radius_px: 10
  label_stride_px: 2
  normalize_by_smaller_mass: 1
threshold:
  positive_scales: [1, 0.7]
  positive_quantile: 0.1
  negative_quantile: 0.99
  blend: 0.5
association_tolerance: 0.2
distance_vote_mass_cells: 5
sift_adequate_matches: 20
sift_rough_matches: 8
geometric_check: 1
ransac_reprojection_px: 5
recognition_min_matches: 6
recognition_min_inliers: 6
recognition_min_outline_px: 100
recognition_max_outline_image_area: 16
recognition_max_aspect_change: 3
recognition_max_distance_ratio: 3
sift_distance_min_inliers: 10
