# Camera with both look_at and orbit: exactly one is allowed.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
  orbit: {target: [0, 0, 0.1], distance_m: 0.3, azimuth_deg: 0, elevation_deg: 20}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.1]
