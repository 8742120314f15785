# Truncated normal without bounds: ripeness can fall outside [0, 1], so min and max are required.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - procedural: {shape: conical, ripeness: {normal: {mean: 0.9, std: 0.1}}}
    position: [0, 0, 0.1]
