# One berry alone in front of the camera cannot be half hidden: nothing stands in front of it.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - procedural: {shape: conical, peduncle: false}
    position: [0, 0, 0.1]
    occlusion: [0.4, 0.8]
