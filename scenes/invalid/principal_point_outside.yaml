# Impossible intrinsics: the principal point cx lies right of a 64 px wide image.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60, cx: 70, cy: 23.5}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.1]
