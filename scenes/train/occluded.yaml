# The broad recipe (broad.yaml) with its plants raised to the berries' height and set around
# them (two to four, 0.2-0.3 m out along x or y, leaving the berries' own space free), so that
# from most camera positions leaves and petioles stand between the camera and some free berries:
# berries in every orientation seen partly through foliage, which broad.yaml's ground-level
# plants rarely hide (the shipped models' third stage; assets/models/README.md). The crowns float
# 0.1-0.19 m above the ground, as plants in a table-top gutter stand above the floor. Nearer
# (0.17 m out and 0.02 m under the berries) a frame's free berries sometimes found no room in
# 200 tries and the render stopped.
include: broad.yaml
seed: 2424
frames: 700
foliage:
  # Plants left and right of the berries...
  - count: {choice: [1, 2]}
    position: [{choice: [-0.3, -0.25, -0.2, 0.2, 0.25, 0.3]}, {uniform: [-0.27, 0.27]}, {uniform: [-0.12, -0.03]}]
    leaf_count: {uniform: [10, 22]}
    leaflet_length_m: {uniform: [0.04, 0.08]}
    truss_count: {uniform: [6, 12]}
    leaf_variation: {uniform: [0.2, 0.8]}
    droop_rad: {uniform: [0.05, 0.5]}
    color_variation: {uniform: [0.2, 1.0]}
    yellowing: {choice: [0, 0.3, 0.7], weights: [6, 2, 1]}
    senescence: {choice: [0, 0.4, 0.8], weights: [6, 2, 1]}
    hue_deg: {normal: {mean: 0, std: 6, min: -15, max: 15}}
    value: {uniform: [0.75, 1.15]}
    lod: 0.35
    variants: 16
  # ...and in front of and behind them.
  - count: {choice: [1, 2]}
    position: [{uniform: [-0.27, 0.27]}, {choice: [-0.3, -0.25, -0.2, 0.2, 0.25, 0.3]}, {uniform: [-0.12, -0.03]}]
    leaf_count: {uniform: [10, 22]}
    leaflet_length_m: {uniform: [0.04, 0.08]}
    truss_count: {uniform: [6, 12]}
    leaf_variation: {uniform: [0.2, 0.8]}
    droop_rad: {uniform: [0.05, 0.5]}
    color_variation: {uniform: [0.2, 1.0]}
    yellowing: {choice: [0, 0.3, 0.7], weights: [6, 2, 1]}
    senescence: {choice: [0, 0.4, 0.8], weights: [6, 2, 1]}
    hue_deg: {normal: {mean: 0, std: 6, min: -15, max: 15}}
    value: {uniform: [0.75, 1.15]}
    lod: 0.35
    variants: 16
