# The D435 foliage bench (scenes/bench/foliage_d435.yaml) with the depth measured by active
# stereo: the projector's dots, the IR pair and StereoSGBM (issue 22).
# `berrysynth bench scenes/bench/foliage_d435_active.yaml`.
include: foliage_d435.yaml
sensor:
  depth_noise: active_stereo
