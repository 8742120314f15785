# Held-out test (issue 23, set b): a shape class that scenes/train/broad.yaml never draws
# (ovoid), generated from seeds of its own, with calyx and stalk, placed and lit exactly as the
# paper's test (../paper/test.yaml).
include: ../paper/test.yaml
seed: 4501
frames: 17
fruit:
  - procedural: &ovoid {shape: ovoid, width_m: {uniform: [0.022, 0.04]}, ripeness: {uniform: [0.6, 1]}, noise_amplitude: {uniform: [0.005, 0.03]}, bend: {uniform: [-0.08, 0.08]}, sepal_count: {uniform: [5, 12]}, sepal_attitude: {choice: [clasping, spreading, reflexed]}, lod: 0.3}
    position: [{uniform: [-0.082, -0.058]}, {uniform: [-0.015, 0.015]}, {uniform: [-0.047, -0.023]}]
    direction: [{normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}]
    spin_deg: {uniform: [0, 360]}
  - procedural: *ovoid
    position: [{uniform: [0.058, 0.082]}, {uniform: [-0.015, 0.015]}, {uniform: [-0.047, -0.023]}]
    direction: [{normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}]
    spin_deg: {uniform: [0, 360]}
  - procedural: *ovoid
    position: [{uniform: [-0.012, 0.012]}, {uniform: [-0.015, 0.015]}, {uniform: [0.023, 0.047]}]
    direction: [{normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}]
    spin_deg: {uniform: [0, 360]}
  - procedural: *ovoid
    position: [{uniform: [-0.012, 0.012]}, {uniform: [-0.015, 0.015]}, {uniform: [-0.047, -0.023]}]
    direction: [{normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}]
    spin_deg: {uniform: [0, 360]}
  - procedural: *ovoid
    position: [{uniform: [-0.082, -0.058]}, {uniform: [-0.015, 0.015]}, {uniform: [0.023, 0.047]}]
    direction: [{normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}]
    spin_deg: {uniform: [0, 360]}
  - procedural: *ovoid
    position: [{uniform: [0.058, 0.082]}, {uniform: [-0.015, 0.015]}, {uniform: [0.023, 0.047]}]
    direction: [{normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}]
    spin_deg: {uniform: [0, 360]}
