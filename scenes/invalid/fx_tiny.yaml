# Impossible intrinsics: fx of 1e-30 px (positive, but rays overflow; once aborted inside Embree).
camera:
  intrinsics: {width: 64, height: 48, fx: 1e-30, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.1]
