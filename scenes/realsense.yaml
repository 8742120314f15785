# The demo scene seen by a RealSense D435 colour stream at 640x480 with its stereo depth model:
# disparity noise, the left invalid band, occlusion shadows, edge dropouts and flying pixels.
# The depth is measured from the depth imager (15 mm right of the colour camera) and aligned to
# the colour grid (sensor.depth_alignment: aligned_to_color, the default).
include: demo.yaml
camera:
  preset: {camera: d435, width: 640, height: 480}
  look_at:
    eye: [{uniform: [-0.02, 0.02]}, -0.32, {uniform: [0.16, 0.2]}]
    target: [0, 0, 0.1]
sensor:
  depth_noise: realsense
