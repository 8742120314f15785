# The broad training recipe of the shipped orientation models (issue 23; assets/models/README.md
# has the train commands). It draws what the spec can draw, so that a model trained on it does
# not learn one look of berry: every shape class but ovoid (held out with its seeds for
# scenes/test/), every berry parameter around the reference's ranges, every ripeness, bare
# bodies without calyx or stalk beside calyxed ones, the bundled meshes (recoloured), free
# berries in every orientation and hanging ones among leaves, one to three plants, one to four
# lights or an overcast sky, coloured backdrops and three ground materials, a D435 with its
# units' calibration spread, ideal, analytic and active-stereo depth, and colour-sensor noise.
# No panorama or picture folder ships with berrysynth: a user who has them adds
# ambient.environment or background.images.
seed: 2323
frames: 1400
camera:
  preset: {camera: d435, width: 640, height: 480, units: 32}
  orbit:
    target: [{uniform: [-0.04, 0.04]}, {uniform: [-0.03, 0.03]}, {uniform: [-0.04, 0.04]}]
    distance_m: {uniform: [0.28, 0.62]}
    azimuth_deg: {uniform: [-180, 180]}
    elevation_deg: {uniform: [-12, 50]}
    roll_deg: {normal: {mean: 0, std: 6}}
background:
  color: {base: [0.62, 0.7, 0.75], hue_deg: {uniform: [-60, 60]}, saturation: {uniform: [0.3, 1.6]},
          value: {uniform: [0.4, 1.2]}}
  ground:
    height_m: -0.22
    material: {choice: [soil, plastic_mulch, table], weights: [3, 2, 1]}
    color: {base: [0.32, 0.26, 0.18], hue_deg: {uniform: [-20, 20]}, value: {uniform: [0.5, 1.4]}}
ambient:
  sky: {base: [0.55, 0.6, 0.68], hue_deg: {uniform: [-20, 20]}, saturation: {uniform: [0.5, 1.5]}}
  ground: [{uniform: [0.2, 0.4]}, {uniform: [0.18, 0.32]}, {uniform: [0.12, 0.25]}]
  intensity: {uniform: [0.25, 1.2]}
lights:
  # The sun, or an overcast sky without one, from any side.
  - {type: directional, count: {choice: [0, 1], weights: [1, 4]},
     direction: [{uniform: [-1, 1]}, {uniform: [-1, 1]}, {uniform: [-1, -0.1]}],
     intensity: {uniform: [1.2, 4.0]}, temperature_k: {uniform: [3500, 7500]}}
  # Grow lights, a flash or a fill light: 0 to 3 more.
  - {type: {choice: [directional, point], weights: [1, 2]}, count: {choice: [0, 1, 2, 3]},
     direction: [{uniform: [-1, 1]}, {uniform: [-1, 1]}, {uniform: [-1, -0.2]}],
     position: [{uniform: [-0.5, 0.5]}, {uniform: [-0.6, 0.6]}, {uniform: [0.0, 0.6]}],
     intensity: {log_uniform: [0.03, 0.4]},
     color: {base: [1, 0.95, 0.9], hue_deg: {uniform: [-40, 40]}, saturation: {uniform: [0, 3]}},
     shadows: false}
foliage:
  - count: {uniform: [1, 3]}
    position: [{uniform: [-0.3, 0.3]}, {uniform: [-0.3, 0.3]}, -0.22]
    leaf_count: {uniform: [8, 22]}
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
fruit:
  # Free berries, stem-to-tip uniform on the sphere, as in the paper's protocol.
  - count: {uniform: [2, 4]}
    procedural: &berry
      shape: {choice: [conical, long_conical, globose, cordate, biconical, wedged, oblate],
              weights: [4, 3, 2, 2, 1, 1, 1]}
      width_m: {normal: {mean: 0.03, std: 0.006, min: 0.018, max: 0.046}}
      length_to_width: {uniform: [0.85, 1.6]}
      ripeness: {uniform: [0, 1]}
      bend: {normal: {mean: 0, std: 0.06, min: -0.15, max: 0.15}}
      calyx_cavity: {uniform: [0.02, 0.1]}
      neck_band: {uniform: [0.02, 0.15]}
      ellipticity: {uniform: [0, 0.15]}
      lobe_amplitude: {uniform: [0, 0.06]}
      noise_amplitude: {uniform: [0.005, 0.04]}
      notch: {choice: [0, 0.04, 0.08], weights: [4, 1, 1]}
      shoulder_tilt: {uniform: [0, 0.08]}
      tip_offset: {uniform: [0, 0.08]}
      achene_count: {uniform: [100, 400]}
      achene_insertion: {choice: [sunken, level, raised], weights: [3, 2, 1]}
      achene_darkening: {uniform: [0.2, 0.9]}
      sepal_count: {uniform: [5, 12]}
      sepal_attitude: {choice: [clasping, spreading, reflexed], weights: [1, 3, 1]}
      calyx_ratio: {uniform: [0.5, 1.4]}
      peduncle_length_m: {uniform: [0.01, 0.07]}
      peduncle_radius_m: {uniform: [0.0008, 0.0018]}
      hue_deg: {normal: {mean: 0, std: 5, min: -15, max: 15}}
      saturation: {uniform: [0.8, 1.2]}
      value: {uniform: [0.75, 1.15]}
      roughness: {uniform: [0.15, 0.6]}
      specular: {uniform: [0.02, 0.08]}
      lod: 0.2
      variants: 96
    position: [{uniform: [-0.09, 0.09]}, {uniform: [-0.05, 0.05]}, {uniform: [-0.06, 0.06]}]
    direction: &sphere [{normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}]
    spin_deg: {uniform: [0, 360]}
  # Bare bodies: no calyx, no stalk, so that the body's shape has to tell where the tip is.
  - count: {uniform: [1, 2]}
    procedural:
      shape: {choice: [conical, long_conical, globose, cordate, biconical, wedged, oblate],
              weights: [4, 3, 2, 2, 1, 1, 1]}
      width_m: {normal: {mean: 0.03, std: 0.006, min: 0.018, max: 0.046}}
      length_to_width: {uniform: [0.85, 1.6]}
      ripeness: {uniform: [0.4, 1]}
      bend: {normal: {mean: 0, std: 0.06, min: -0.15, max: 0.15}}
      calyx_cavity: {uniform: [0.0, 0.1]}
      neck_band: {uniform: [0.02, 0.15]}
      ellipticity: {uniform: [0, 0.15]}
      noise_amplitude: {uniform: [0.0, 0.04]}
      achene_count: {uniform: [0, 400]}
      achene_insertion: {choice: [sunken, level, raised], weights: [3, 2, 1]}
      hue_deg: {normal: {mean: 0, std: 5, min: -15, max: 15}}
      value: {uniform: [0.75, 1.15]}
      roughness: {uniform: [0.15, 0.6]}
      calyx: false
      peduncle: false
      lod: 0.2
      variants: 48
    position: [{uniform: [-0.09, 0.09]}, {uniform: [-0.05, 0.05]}, {uniform: [-0.06, 0.06]}]
    direction: *sphere
    spin_deg: {uniform: [0, 360]}
  # The bundled meshes and the paper's six (scenes/train/library.jsonl; no ovoid), recoloured.
  - count: {choice: [0, 1, 2]}
    library: library.jsonl
    material:
      tint: {base: [1, 1, 1], hue_deg: {uniform: [-10, 10]}, value: {uniform: [0.75, 1.15]}}
      roughness: {uniform: [0.15, 0.6]}
      specular: {uniform: [0.02, 0.08]}
    position: [{uniform: [-0.09, 0.09]}, {uniform: [-0.05, 0.05]}, {uniform: [-0.06, 0.06]}]
    direction: *sphere
    spin_deg: {uniform: [0, 360]}
  # Berries hanging on the plants' trusses, among their leaves.
  - count: {uniform: [1, 4]}
    procedural: *berry
    position: on_plants
    orientation: {hanging: {spread_deg: 40}}
    spin_deg: {uniform: [0, 360]}
sensor:
  depth_noise: {choice: [none, realsense, active_stereo], weights: [2, 2, 1]}
  stereo:
    subpixel_px: {uniform: [0.05, 0.2]}
    edge_dropout_probability: {uniform: [0.2, 0.5]}
    speckle_dropout_probability: {uniform: [0.001, 0.006]}
  color: {exposure_ev: {uniform: [-0.8, 0.8]}, white_balance_k: {uniform: [4000, 8000]},
          vignetting: {uniform: [0, 0.3]}, full_well_e: 6000, read_noise_e: {uniform: [0.5, 5]}}
