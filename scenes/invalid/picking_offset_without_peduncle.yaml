# A picking point on a berry without a stalk: peduncle: false contradicts picking_offset_m.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - procedural: {peduncle: false, picking_offset_m: 0.01}
    position: [0, 0, 0.1]
