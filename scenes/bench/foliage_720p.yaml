# scenes/bench/foliage.yaml at 1280x720 (same field of view).
include: foliage.yaml
camera:
  intrinsics: {width: 1280, height: 720, fx: 1232, fy: 1232}
  orbit:
    target: [0, 0, 0.1]
    distance_m: {uniform: [0.55, 0.65]}
    azimuth_deg: {uniform: [-100, -80]}
    elevation_deg: {uniform: [10, 25]}
