# A picking point that can lie beyond the stalk: picking_offset_m reaches 0.05 m, the stalk can be 0.03 m.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - procedural:
      peduncle_length_m: {uniform: [0.03, 0.06]}
      picking_offset_m: {uniform: [0.005, 0.05]}
    position: [0, 0, 0.1]
