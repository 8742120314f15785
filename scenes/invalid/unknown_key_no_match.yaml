# Unknown key with no close match: background has no 'colour_space'; the message lists the valid keys.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
background: {colour_space: srgb}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.1]
