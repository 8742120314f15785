# Procedural berry translucency outside [0, 1]: a normal whose max reaches 1.5.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - procedural: {translucency: {normal: {mean: 0.5, std: 0.2, min: 0, max: 1.5}}}
    position: [0, 0, 0.1]
