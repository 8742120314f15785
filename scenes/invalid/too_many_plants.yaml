# Two plant groups of 150 plants: over the per-frame limit of 200.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
foliage:
  - {count: 150, position: [0, 0.1, 0]}
  - {count: 150, position: [0, 0.2, 0]}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.1]
