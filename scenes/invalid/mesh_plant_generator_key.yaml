# A mesh plant with a key that shapes a generated plant: the mesh cannot take it.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.5, 0.2], target: [0, 0, 0]}
foliage:
  - {mesh: meshes/box.obj, position: [0, 0, 0.05], leaf_count: 12}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.3]
