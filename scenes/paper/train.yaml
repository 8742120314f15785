# The paper's protocol (Wagner et al., ICRA 2021), training half: see README.md.
seed: 2021
frames: 520
camera:
  intrinsics: {width: 640, height: 480, fx: 616, fy: 616}
  look_at:
    eye: [{uniform: [-0.2, 0.2]}, {uniform: [-0.6, -0.35]}, {uniform: [-0.15, 0.25]}]
    target: [{uniform: [-0.03, 0.03]}, {uniform: [-0.02, 0.02]}, {uniform: [-0.03, 0.03]}]
    up: [0, 0, 1]
background:
  color: [0.55, 0.65, 0.45]
  ground: {color: [0.35, 0.25, 0.15], height_m: -0.15}
ambient: {intensity: {uniform: [0.4, 1.1]}}
lights:
  - type: directional
    direction: [{uniform: [-1, 1]}, {uniform: [-0.5, 1]}, {uniform: [-1, -0.2]}]
    intensity: {uniform: [1.2, 3.0]}
fruit:
  - mesh: meshes/berry_conical.ply
    stem: [0, 0, 0]
    tip: [0, 0, -0.033]
    position: [{uniform: [-0.082, -0.058]}, {uniform: [-0.015, 0.015]}, {uniform: [0.023, 0.047]}]
    # Uniform on the sphere except two held-out regions of the camera-frame state space (about
    # 9 % of it); test.yaml draws from the whole sphere, so its error map shows them.
    orientation: &held_out
      uniform:
        exclude:
          - {azimuth_deg: [15, 75], elevation_deg: [10, 45]}
          - {azimuth_deg: [-165, -105], elevation_deg: [-50, -15]}
    spin_deg: {uniform: [0, 360]}
  - mesh: meshes/berry_globose.ply
    stem: [0, 0, 0]
    tip: [0, 0, -0.02565]
    position: [{uniform: [-0.012, 0.012]}, {uniform: [-0.015, 0.015]}, {uniform: [0.023, 0.047]}]
    orientation: *held_out
    spin_deg: {uniform: [0, 360]}
  - mesh: meshes/berry_cordate.ply
    stem: [0, 0, 0]
    tip: [0, 0, -0.03795]
    position: [{uniform: [0.058, 0.082]}, {uniform: [-0.015, 0.015]}, {uniform: [0.023, 0.047]}]
    orientation: *held_out
    spin_deg: {uniform: [0, 360]}
  - mesh: meshes/berry_long_conical.ply
    stem: [0, 0, 0]
    tip: [0, 0, -0.0364]
    position: [{uniform: [-0.082, -0.058]}, {uniform: [-0.015, 0.015]}, {uniform: [-0.047, -0.023]}]
    orientation: *held_out
    spin_deg: {uniform: [0, 360]}
  - mesh: meshes/berry_wedged.ply
    stem: [0, 0, 0]
    tip: [0, 0, -0.0372]
    position: [{uniform: [-0.012, 0.012]}, {uniform: [-0.015, 0.015]}, {uniform: [-0.047, -0.023]}]
    orientation: *held_out
    spin_deg: {uniform: [0, 360]}
  - mesh: meshes/berry_biconical.ply
    stem: [0, 0, 0]
    tip: [0, 0, -0.0377]
    position: [{uniform: [0.058, 0.082]}, {uniform: [-0.015, 0.015]}, {uniform: [-0.047, -0.023]}]
    orientation: *held_out
    spin_deg: {uniform: [0, 360]}
