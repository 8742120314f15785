# A scene mesh's rotation with two angles: rotation_deg takes three, about X, Y and Z.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.5, 0.2], target: [0, 0, 0]}
scene_meshes:
  - {mesh: meshes/box.obj, rotation_deg: [0, 90]}
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.3]
