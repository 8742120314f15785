# background.images names a folder without pictures (scenes/invalid/meshes holds meshes only).
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}
background: {images: meshes}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.1]
