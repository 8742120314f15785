# Wrong type: camera.intrinsics.fx is a word, not a number.
camera:
  intrinsics: {width: 64, height: 48, fx: wide, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.1]
