# Unknown depth alignment: the depth image is either on the colour grid or the depth stream's own.
camera:
  preset: {camera: d435, width: 640, height: 480}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.1]
sensor: {depth_noise: realsense, depth_alignment: colour}
