# The exclude region covers every camera-frame orientation, so no direction can be drawn.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.1]
    orientation: {uniform: {exclude: [{azimuth_deg: [-180, 180], elevation_deg: [-90, 90]}]}}
