# A ripe berry close up, hanging before a plant over soil, lit by the sun from the upper left:
# the base of the lighting pictures (tools/camera-pictures overrides its lights and sensor).
seed: 5
frames: 1
camera:
  preset: {camera: d435, width: 640, height: 480}
  look_at: {eye: [0.02, -0.2, 0.16], target: [0, 0, 0.1]}
background:
  color: [0.7, 0.78, 0.86]
  ground: {color: [0.3, 0.22, 0.15]}
ambient: {sky: [0.6, 0.66, 0.75], ground: [0.3, 0.26, 0.2], intensity: 0.6}
lights:
  - {type: directional, direction: [0.5, 0.4, -1], temperature_k: 5500, intensity: 3}
foliage:
  - count: 1
    position: [0, 0.2, 0]
    yaw_deg: 30
    leaf_count: 14
    lod: 0.6
    variants: 1
fruit:
  - procedural:
      shape: conical
      width_m: 0.032
      ripeness: 0.95
      lod: 0.8
    position: [0, 0, 0.1]
    orientation: {fixed: [0.25, 0.3, -1]}
