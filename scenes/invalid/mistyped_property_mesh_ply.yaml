# Binary PLY with a mistyped property type ("fgoat"): assimp 5.2 once aborted in a failed internal check (found by tools/fuzz).
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - mesh: meshes/mistyped_property.ply
    stem: [0, 0, 0]
    tip: [0, 0, -0.03]
    position: [0, 0, 0.1]
