# The IR pair is rendered by active stereo only, so ir_images needs it in every frame.
camera:
  preset: {camera: d435, width: 640, height: 480}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.1]
sensor: {depth_noise: {choice: [realsense, active_stereo]}}
output: {ir_images: true}
