# A sweep (docs/scene-spec.md "Sweeps"): the RealSense demo scene with the key light dim or
# bright, the front-left berry absent or present, and ideal or D435 stereo depth: 2 x 2 x 2 = 8
# datasets of 4 frames each.
#   berrysynth sweep scenes/sweep_light_noise.yaml -o out/sweep
base: realsense.yaml
grid:
  lights.0.intensity: [1.5, 3.0]
  fruit.0.count: [0, 1]
  sensor.depth_noise: [none, realsense]
