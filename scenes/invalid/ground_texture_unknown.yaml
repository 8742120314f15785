# Unknown ground texture: the ground is the material's procedural tile or one flat colour.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0]}
background:
  ground: {material: soil, texture: marble}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.03]
