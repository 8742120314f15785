# Orbit elevation of 90 degrees: the camera would look straight down its up axis.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  orbit: {target: [0, 0, 0.1], distance_m: 0.3, azimuth_deg: 0, elevation_deg: 90}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.1]
