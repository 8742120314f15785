# berrysynth demo: six strawberries of different shapes and ripeness, at different orientations,
# in front of a soil-coloured ground plane. Meshes come from assets/strawberry (tools/make-assets);
# their stem and tip points are in assets/strawberry/library.jsonl.
seed: 2026
frames: 4
camera:
  intrinsics: {width: 640, height: 480, fx: 616, fy: 616, cx: 319.5, cy: 239.5}
  look_at:
    eye: [{uniform: [-0.02, 0.02]}, -0.32, {uniform: [0.16, 0.2]}]
    target: [0, 0, 0.1]
background:
  color: [0.62, 0.74, 0.88]
  ground: {color: [0.36, 0.26, 0.18]}
ambient: {sky: [0.55, 0.62, 0.72], ground: [0.3, 0.24, 0.2], intensity: 0.8}
lights:
  - {type: directional, direction: [0.4, 0.6, -1], intensity: {uniform: [2.5, 3.5]}}
  - {type: point, position: [-0.3, -0.4, 0.5], color: [1.0, 0.95, 0.85], intensity: 0.25}
fruit:
  - {mesh: ../assets/strawberry/conical_01.ply, stem: [0, 0, 0], tip: [0, 0, -0.0319],
     position: [-0.1, 0, 0.13], direction: [0, 0, -1], spin_deg: {uniform: [0, 360]}}
  - {mesh: ../assets/strawberry/long_conical_04.ply, stem: [0, 0, 0], tip: [0, 0, -0.042],
     position: [-0.033, 0.0, 0.13], direction: [1, 0, -0.4], spin_deg: {uniform: [0, 360]}}
  - {mesh: ../assets/strawberry/globose_08.ply, stem: [0, 0, 0], tip: [0, 0, -0.0361],
     position: [0.033, 0, 0.13], direction: [0, -1, 0], spin_deg: {uniform: [0, 360]}}
  - {mesh: ../assets/strawberry/wedged_16.ply, stem: [0, 0, 0], tip: [0, 0, -0.0408],
     position: [0.1, 0.0, 0.13], direction: [-0.5, 0.5, -0.7], spin_deg: {uniform: [0, 360]}}
  - {mesh: ../assets/strawberry/conical_03.ply, stem: [0, 0, 0], tip: [0, 0, -0.0253],
     position: [-0.05, -0.06, 0.07], direction: [0.3, -0.2, 1], spin_deg: {uniform: [0, 360]}}
  - {mesh: ../assets/strawberry/cordate_10.ply, stem: [0, 0, 0], tip: [0, 0, -0.0368],
     position: [0.05, -0.05, 0.065], direction: [{normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}, {normal: {mean: 0, std: 1}}]}
