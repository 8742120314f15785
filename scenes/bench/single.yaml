# The speed issue's single-berry scene: one procedural berry on a plain background, 640x480
# (the paper's single-berry crops). `berrysynth bench scenes/bench/single.yaml`.
seed: 8
frames: 400
camera:
  intrinsics: {width: 640, height: 480, fx: 616, fy: 616}
  orbit:
    target: [0, 0, 0]
    distance_m: {uniform: [0.25, 0.4]}
    azimuth_deg: {uniform: [-180, 180]}
    elevation_deg: {uniform: [-30, 60]}
background:
  color: [0.55, 0.65, 0.45]
ambient: {intensity: 0.8}
lights:
  - {type: directional, direction: [0.3, 0.5, -1], intensity: 2.5}
fruit:
  - procedural:
      shape: {choice: [conical, long_conical, globose, cordate, biconical, wedged, ovoid, oblate]}
      width_m: {uniform: [0.022, 0.04]}
      ripeness: {uniform: [0.4, 1.0]}
      lod: 0.5
      variants: 32
    position: [0, 0, 0]
    orientation: uniform
    spin_deg: {uniform: [0, 360]}
