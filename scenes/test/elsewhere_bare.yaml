# Held-out test set: scenes/paper/test.yaml (its camera, light, background, six positions and
# orientation draws) with berries berrysynth did not make: each fruit draws one of the 6 Blender
# meshes without a calyx or stalk (the red body alone) in scenes/test/elsewhere/bare.jsonl
# (made by tools/make-elsewhere-berries: GLB, DAE and OBJ in mixed units and axes).
seed: 5102
frames: 34
camera:
  intrinsics: {width: 640, height: 480, fx: 616, fy: 616}
  look_at:
    eye: [{uniform: [-0.25, 0.25]}, {uniform: [-0.55, -0.4]}, {uniform: [-0.1, 0.3]}]
    target: [{uniform: [-0.03, 0.03]}, {uniform: [-0.02, 0.02]}, {uniform: [-0.03, 0.03]}]
    up: [0, 0, 1]
background:
  color: [0.62, 0.72, 0.85]
  ground: {color: [0.3, 0.3, 0.22], height_m: -0.18}
ambient:
  sky: [0.5, 0.55, 0.65]
  intensity: {uniform: [0.3, 0.8]}
lights:
  - type: directional
    direction: [{uniform: [-1, 1]}, {uniform: [-1, 0.5]}, {uniform: [-1, -0.4]}]
    color: [1.0, 0.92, 0.8]
    intensity: {uniform: [2.0, 3.5]}
  - type: point
    position: [{uniform: [-0.4, 0.4]}, {uniform: [-0.5, -0.2]}, {uniform: [0.1, 0.4]}]
    intensity: {uniform: [0.05, 0.2]}
fruit:
  - library: elsewhere/bare.jsonl
    position: [{uniform: [-0.082, -0.058]}, {uniform: [-0.015, 0.015]}, {uniform: [-0.047, -0.023]}]
    direction: [{normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}]
    spin_deg: {uniform: [0, 360]}
  - library: elsewhere/bare.jsonl
    position: [{uniform: [0.058, 0.082]}, {uniform: [-0.015, 0.015]}, {uniform: [-0.047, -0.023]}]
    direction: [{normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}]
    spin_deg: {uniform: [0, 360]}
  - library: elsewhere/bare.jsonl
    position: [{uniform: [-0.012, 0.012]}, {uniform: [-0.015, 0.015]}, {uniform: [0.023, 0.047]}]
    direction: [{normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}]
    spin_deg: {uniform: [0, 360]}
  - library: elsewhere/bare.jsonl
    position: [{uniform: [-0.012, 0.012]}, {uniform: [-0.015, 0.015]}, {uniform: [-0.047, -0.023]}]
    direction: [{normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}]
    spin_deg: {uniform: [0, 360]}
  - library: elsewhere/bare.jsonl
    position: [{uniform: [-0.082, -0.058]}, {uniform: [-0.015, 0.015]}, {uniform: [0.023, 0.047]}]
    direction: [{normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}]
    spin_deg: {uniform: [0, 360]}
  - library: elsewhere/bare.jsonl
    position: [{uniform: [0.058, 0.082]}, {uniform: [-0.015, 0.015]}, {uniform: [0.023, 0.047]}]
    direction: [{normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}]
    spin_deg: {uniform: [0, 360]}
