# A small valid procedural spec: orbit camera, distributions, exclude regions, sensor and output.
seed: 7
frames: 2
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  orbit: {target: [0, 0, 0.1], distance_m: {uniform: [0.25, 0.35]}, azimuth_deg: {normal: {mean: 0, std: 20, min: -60, max: 60}}, elevation_deg: 10}
background: {color: [0.4, 0.5, 0.6], ground: {color: [0.3, 0.3, 0.2], height_m: 0}}
ambient: {intensity: {log_uniform: [0.5, 1.5]}}
lights:
  - {type: directional, direction: [0, 1, -1], intensity: 2}
fruit:
  - procedural: {shape: {choice: [conical, globose], weights: [2, 1]}, width_m: {uniform: [0.02, 0.035]}, ripeness: 0.9}
    count: {choice: [1, 2]}
    position: [{uniform: [-0.05, 0.05]}, 0, 0.1]
    orientation: {uniform: {exclude: [{azimuth_deg: [30, 60], elevation_deg: [-10, 10]}]}}
    spin_deg: {uniform: [0, 360]}
output: {image_format: jpg, jpeg_quality: 90}
