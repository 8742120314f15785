# Weights count mismatch: three shapes but only two weights.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - procedural: {shape: {choice: [conical, globose, ovoid], weights: [1, 2]}}
    position: [0, 0, 0.1]
