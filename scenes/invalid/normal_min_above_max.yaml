# Distribution with min > max: the truncated normal's min is above its max.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - procedural: {shape: conical, ripeness: {normal: {mean: 0.8, std: 0.1, min: 0.9, max: 0.5}}}
    position: [0, 0, 0.1]
