# The speed issue's foliage scene: 640x480, 20 procedural berries among 4 plants, about 200k
# triangles in view. `berrysynth bench scenes/bench/foliage.yaml`; at 1280x720 with
# `berrysynth bench scenes/bench/foliage_720p.yaml`.
seed: 7
frames: 200
camera:
  intrinsics: {width: 640, height: 480, fx: 616, fy: 616}
  orbit:
    target: [0, 0, 0.1]
    distance_m: {uniform: [0.55, 0.65]}
    azimuth_deg: {uniform: [-100, -80]}
    elevation_deg: {uniform: [10, 25]}
background:
  color: [0.7, 0.78, 0.86]
  ground: {color: [0.3, 0.22, 0.15]}
ambient: {intensity: 0.8}
lights:
  - {type: directional, direction: [0.3, 0.5, -1], intensity: {uniform: [2.0, 3.0]}}
foliage:
  - count: 4
    position: [{uniform: [-0.2, 0.2]}, {uniform: [0.0, 0.1]}, 0]
    leaf_count: 16
    lod: 0.35
    variants: 8
fruit:
  - count: 20
    procedural:
      shape: {choice: [conical, long_conical, globose, cordate, wedged]}
      width_m: {uniform: [0.024, 0.036]}
      ripeness: {uniform: [0.5, 1.0]}
      lod: 0.2
      variants: 40
    position: on_plants
    orientation: {hanging: {spread_deg: 30}}
    spin_deg: {uniform: [0, 360]}
