# Sepals for a berry without a calyx: calyx: false contradicts sepal_count.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - procedural: {calyx: false, sepal_count: 6}
    position: [0, 0, 0.1]
