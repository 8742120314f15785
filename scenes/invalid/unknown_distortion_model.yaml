# Unknown distortion model: 'fisheye' is not one of librealsense's models.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60, distortion_model: fisheye}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.1]
