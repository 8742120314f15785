# The foliage bench through the D435 (issue 22): scenes/bench/foliage.yaml with the colour camera
# replaced by the D435 preset at 640x480 and depth measured by the analytic stereo model
# (`depth_noise: realsense`). `berrysynth bench scenes/bench/foliage_d435.yaml`; the same with
# the IR pair matched: scenes/bench/foliage_d435_active.yaml.
include: foliage.yaml
camera:
  preset: {camera: d435, width: 640, height: 480}
  orbit:
    target: [0, 0, 0.1]
    distance_m: {uniform: [0.55, 0.65]}
    azimuth_deg: {uniform: [-100, -80]}
    elevation_deg: {uniform: [10, 25]}
sensor:
  depth_noise: realsense
