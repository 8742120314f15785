# Colour out of range: sRGB components must lie in [0, 1], 255 is an 8-bit value.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
background: {color: [255, 255, 255]}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.1]
