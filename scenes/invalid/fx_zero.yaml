# Impossible intrinsics: fx is 0 (a focal length must be positive).
camera:
  intrinsics: {width: 64, height: 48, fx: 0, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.1]
