# A greenhouse tray bench (assets/scene/bench_table.obj: 204 triangles, tools/make-bench-table) with
# three strawberry plants standing in its tray; berries hang from the trusses that reach over its
# long edge. The bench is a scene mesh (docs/scene-spec.md "scene_meshes"): it hides what is
# behind it, casts shadows and keeps fruit out, and is an instance of category 6 (other).
seed: 5
frames: 4
camera:
  intrinsics: {width: 640, height: 480, fx: 560, fy: 560}
  orbit:
    target: [{uniform: [-0.15, 0.15]}, -0.2, 0.72]
    distance_m: {uniform: [0.65, 0.85]}
    azimuth_deg: {uniform: [-115, -65]}
    elevation_deg: {uniform: [0, 25]}
background:
  color: [0.72, 0.76, 0.8]
  ground: {color: [0.34, 0.32, 0.3]}
ambient: {intensity: 0.7}
lights:
  - {type: directional, direction: [0.3, 0.5, -1], intensity: 2.5}
scene_meshes:
  - mesh: ../assets/scene/bench_table.obj
foliage:
  - count: 3
    position: [{uniform: [-0.4, 0.4]}, {uniform: [-0.1, -0.05]}, 0.78]
    leaf_count: {uniform: [12, 18]}
    lod: 0.35
    variants: 3
fruit:
  - count: 6
    procedural: {shape: {choice: [conical, globose, wedged]}, ripeness: {uniform: [0.4, 1]}, variants: 6}
    position: on_plants
    orientation: {hanging: {spread_deg: 20}}
