# Fruit on_plants, and the only plants are a mesh that lists no truss points: none can hang.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.5, 0.2], target: [0, 0, 0]}
foliage:
  - {mesh: meshes/box.obj, position: [0, 0, 0.05]}
fruit:
  - procedural: {shape: conical}
    position: on_plants
