# A directional light whose direction is the zero vector.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
lights:
  - {type: directional, direction: [0, 0, 0]}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.1]
