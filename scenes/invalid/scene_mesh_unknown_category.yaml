# A scene mesh cannot be fruit: its category is plant, ground or other.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.5, 0.2], target: [0, 0, 0]}
scene_meshes:
  - {mesh: meshes/box.obj, category: strawberry}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.3]
