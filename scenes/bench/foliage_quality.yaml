# The foliage bench with anti-aliasing and ambient occlusion (issue 20): scenes/bench/foliage.yaml
# with 2x2 subpixel rays on the edge pixels and one occlusion ray a pixel (filtered over 9x9
# pixels of the same surface). `berrysynth bench scenes/bench/foliage_quality.yaml`.
include: foliage.yaml
render:
  antialias: 2
  ambient_occlusion: {rays: 1}
