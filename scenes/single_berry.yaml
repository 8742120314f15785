# One berry on a plain background (the paper's Fig. 1 setting, single-berry crops): a procedural
# berry of any shape and ripeness at any orientation, seen from 0.25-0.45 m by a D435 colour camera.
seed: 1
frames: 16
camera:
  preset: {camera: d435, width: 640, height: 480}
  orbit:
    target: [{uniform: [-0.02, 0.02]}, {uniform: [-0.02, 0.02]}, {uniform: [-0.02, 0.02]}]
    distance_m: {uniform: [0.25, 0.45]}
    azimuth_deg: {uniform: [-180, 180]}
    elevation_deg: {uniform: [-20, 60]}
background:
  color: [0.55, 0.65, 0.45]
ambient: {intensity: {uniform: [0.5, 1.0]}}
lights:
  - {type: directional, direction: [{uniform: [-1, 1]}, {uniform: [-1, 1]}, -1], intensity: {uniform: [1.5, 3.0]}}
fruit:
  - procedural:
      shape: {choice: [conical, long_conical, globose, cordate, biconical, wedged, ovoid, oblate]}
      width_m: {normal: {mean: 0.03, std: 0.005, min: 0.02, max: 0.045}}
      ripeness: {uniform: [0.3, 1.0]}
      bend: {normal: {mean: 0, std: 0.05, min: -0.15, max: 0.15}}
      lod: 0.5
    position: [0, 0, 0]
    orientation: uniform
    spin_deg: {uniform: [0, 360]}
