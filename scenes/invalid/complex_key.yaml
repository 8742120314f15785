# Non-scalar key: a list used as a map key (once exit 3 'bad conversion' with no location).
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
ambient: {[sky, ground]: [0.5, 0.5, 0.5]}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.1]
