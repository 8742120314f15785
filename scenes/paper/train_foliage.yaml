# The paper's training set among three strawberry plants: their crowns stand 0.3-0.36 m in front of
# the berries, so the camera often looks through their petioles and leaves (occlusion; see README.md).
include: train.yaml
seed: 2121
frames: 520
foliage:
  - count: 3
    position: [{uniform: [-0.12, 0.12]}, {uniform: [-0.36, -0.3]}, {uniform: [-0.1, -0.04]}]
    leaf_count: {uniform: [10, 16]}
    leaflet_length_m: {uniform: [0.05, 0.07]}
    lod: 0.35
    variants: 6
