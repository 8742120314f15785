# Held-out test (issue 23, set b, bare): berrysynth's own berries of every shape class from
# seeds of their own, without calyx or stalk, so that only the body's shape shows the axis;
# placed and lit exactly as the paper's test (../paper/test.yaml).
include: ../paper/test.yaml
seed: 4601
frames: 34
fruit:
  - procedural: &bare {shape: {choice: [conical, long_conical, globose, cordate, biconical, wedged, ovoid, oblate]}, width_m: {uniform: [0.022, 0.04]}, ripeness: {uniform: [0.6, 1]}, noise_amplitude: {uniform: [0.005, 0.03]}, calyx: false, peduncle: false, lod: 0.3}
    position: [{uniform: [-0.082, -0.058]}, {uniform: [-0.015, 0.015]}, {uniform: [-0.047, -0.023]}]
    direction: [{normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}]
    spin_deg: {uniform: [0, 360]}
  - procedural: *bare
    position: [{uniform: [0.058, 0.082]}, {uniform: [-0.015, 0.015]}, {uniform: [-0.047, -0.023]}]
    direction: [{normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}]
    spin_deg: {uniform: [0, 360]}
  - procedural: *bare
    position: [{uniform: [-0.012, 0.012]}, {uniform: [-0.015, 0.015]}, {uniform: [0.023, 0.047]}]
    direction: [{normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}]
    spin_deg: {uniform: [0, 360]}
  - procedural: *bare
    position: [{uniform: [-0.012, 0.012]}, {uniform: [-0.015, 0.015]}, {uniform: [-0.047, -0.023]}]
    direction: [{normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}]
    spin_deg: {uniform: [0, 360]}
  - procedural: *bare
    position: [{uniform: [-0.082, -0.058]}, {uniform: [-0.015, 0.015]}, {uniform: [0.023, 0.047]}]
    direction: [{normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}]
    spin_deg: {uniform: [0, 360]}
  - procedural: *bare
    position: [{uniform: [0.058, 0.082]}, {uniform: [-0.015, 0.015]}, {uniform: [0.023, 0.047]}]
    direction: [{normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}]
    spin_deg: {uniform: [0, 360]}
