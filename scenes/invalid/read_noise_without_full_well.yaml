# Read noise is counted in electrons of a full well: it needs sensor.color.full_well_e.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.1]
sensor:
  color: {read_noise_e: 4}
