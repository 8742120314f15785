# A scene mesh whose file is not there: the error names the path as looked for.
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.5, 0.2], target: [0, 0, 0]}
scene_meshes:
  - mesh: meshes/bench.obj
fruit:
  - procedural: {shape: conical}
    position: [0, 0, 0.3]
