# Mesh header never ends: meshes/no_end_header.ply has no end_header line (once hung assimp forever).
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - mesh: meshes/no_end_header.ply
    stem: [0, 0, 0]
    tip: [0, 0, -0.03]
    position: [0, 0, 0.1]
