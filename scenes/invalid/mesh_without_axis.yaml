# Mesh fruit without an axis: no stem/tip in the spec and no stem/tip nodes in the PLY.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - mesh: ../../assets/strawberry/conical_01.ply
    position: [0, 0, 0.1]
