# log_uniform with a zero bound: log-uniform needs 0 < low.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
ambient: {intensity: {log_uniform: [0, 2]}}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.1]
