# Held-out test (issue 23, set c): the paper's test (../paper/test.yaml: its six berry meshes,
# light, backdrop, placement and the whole orientation sphere) seen by a D435 whose depth is
# active stereo (the projector's dots, the IR pair and semi-global matching), with colour-sensor
# noise, exposure and white balance drawn per frame.
include: ../paper/test.yaml
seed: 4402
camera:
  preset: {camera: d435, width: 640, height: 480}
  look_at:
    eye: [{uniform: [-0.25, 0.25]}, {uniform: [-0.55, -0.4]}, {uniform: [-0.1, 0.3]}]
    target: [{uniform: [-0.03, 0.03]}, {uniform: [-0.02, 0.02]}, {uniform: [-0.03, 0.03]}]
    up: [0, 0, 1]
sensor:
  depth_noise: active_stereo
  color: {exposure_ev: {uniform: [-0.5, 0.5]}, white_balance_k: {uniform: [4500, 7000]},
          vignetting: {uniform: [0, 0.2]}, full_well_e: 6000, read_noise_e: {uniform: [1, 3]}}
