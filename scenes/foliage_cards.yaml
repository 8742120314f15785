# Berries among alpha-textured leaf cards (docs/scene-spec.md foliage[].leaves): scenes/foliage.yaml
# with each leaflet a card whose texture's alpha is its serrated outline. The raster and the ray
# cast both drop the transparent texels, so the instance map shows leaf outlines, not cards
# (tests/renderer/renderer_test.cpp renders this spec and checks that the two passes agree).
include: foliage.yaml
foliage:
  - count: 3
    position: [{uniform: [-0.22, 0.22]}, {uniform: [0.02, 0.12]}, 0]
    leaf_count: {uniform: [14, 22]}
    leaflet_length_m: {uniform: [0.05, 0.075]}
    lod: 0.5
    variants: 6
    leaves: cards
sensor: {depth_noise: none}
