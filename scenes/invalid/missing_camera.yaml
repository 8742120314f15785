# Missing section: the spec has no camera.
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.1]
