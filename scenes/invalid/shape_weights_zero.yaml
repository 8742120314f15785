# Shape weights all zero: no shape could ever be drawn (once silently drew the last shape).
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - procedural: {shape: {choice: [conical, globose], weights: [0, 0]}}
    position: [0, 0, 0.1]
