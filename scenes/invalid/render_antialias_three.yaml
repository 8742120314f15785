# render.antialias takes 1, 2 or 4 samples along a pixel's side: 3 is refused.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.2], target: [0, 0, 0]}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0]
render:
  antialias: 3
