// Active stereo: what a D4xx measures by matching its two IR images of a scene lit by its own
// dot projector (spec `depth_noise: active_stereo`), in three steps.
//
//   1. Projector. A pseudo-random dot pattern (MakeDotPattern) over the emitter's field of
//      projection with the camera's dot count (scene::RealSenseCamera, sources in
//      scene/camera_presets.cpp), cast from the emitter's pose: the renderer casts each imager's
//      view with the emitter as a point light with shadow rays, so the pattern is occluded
//      (projector shadows), and it falls off as 1/r² with the distance from the emitter.
//   2. IR pair (ShadeIr, ExposeIr). Each imager's view, from its own pose (the left one is the
//      depth stream, the right one +baseline along x), shaded in the near infrared with the
//      lighting pass's BRDF (renderer/rasterizer.cpp: Lambert plus GGX) under the projected dots,
//      the frame's lights and its ambient, with an IR reflectance per material (IrReflectance)
//      and the dots' laser speckle, independent in each imager, then exposed (an auto exposure
//      on the left image's bright end, times ir_exposure) with shot and read noise, to 8 bits.
//   3. Matching (MatchIrPair). OpenCV's StereoSGBM (block cost, semi-global matching along 3
//      paths, parabolic subpixel fit to 1/16 px, its fixed 3x3 median, the pseudo left-right
//      check) at the depth stream's own resolution over the D4's 126 px search range, its
//      disparity refined to the SSD minimum of the matching window between the two images
//      interpolated (the parabola locks to whole pixels, the .cpp says more), then the
//      D4's post-processing controls as librealsense names them (STDepthControlGroup:
//      second peak, texture difference and count, score, left-right agreement), in units of
//      our own; then Min-Z, the range limit and the left band, and Z = f·B / d.
//
// Every draw (the dots, the IR noise) comes from the frame's seed and the pattern seed through
// scene::Rng; StereoSGBM works in 4 fixed stripes whatever the thread count, so a frame
// reproduces exactly.
#pragma once

#include <opencv2/core.hpp>
#include <cstdint>
#include <vector>

#include "renderer/stereo_depth.h"
#include "scene/frame.h"

namespace berrysynth::renderer {

// The emitter's pattern as a pinhole "slide" looking along the emitter's +z: relative radiant
// intensity per slide pixel (a dot's centre is its own strength, 0.6-1), Gaussian dots.
struct DotPattern {
    cv::Mat slide;  // CV_32F
    double fx = 0, fy = 0, cx = 0, cy = 0;  // slide pixel of a direction (x, y, 1): fx x + cx
    // What it was made from (a renderer reuses the last pattern while these hold).
    double hfov_deg = 0, vfov_deg = 0;
    int dots = 0;
    int64_t seed = -1;
};
DotPattern MakeDotPattern(const scene::RealSenseCamera& camera, int64_t pattern_seed);

// The emitter as one imager sees it: its centre and orientation in that imager's camera frame
// and its power (sensor.stereo.emitter_power).
struct Emitter {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Matrix3d imager_from_emitter = Eigen::Matrix3d::Identity();
    double power = 1;
};

// One imager's ray cast (RayCaster::Begin with normals, the emitter as frame.lights[0]).
struct IrSurface {
    cv::Mat instance_ids, depth_m, normals;
    std::vector<cv::Mat> lit;  // one per light with shadows, the emitter's first
};

// Near-infrared (around the D4xx's 850 nm) diffuse reflectance of an instance. Fruit, plants,
// stalks and flowers carry typical NIR values (UNVERIFIED for these cultivars, see the .cpp);
// the ground and imported meshes have no NIR data, so their visible albedo (the luminance of
// the mean vertex colour with its material) stands in.
double IrReflectance(const scene::Instance& instance);

// The linear IR radiance seen by the imager of `frame` (its camera, pose, lights with
// lights[0] the emitter, ambient), in the lighting pass's units (a white Lambert surface facing
// a light of intensity 1 shows 1). `reflectance`: IrReflectance per instance, in order. The
// dots carry laser speckle of `speckle_contrast`, drawn per pixel from `seed` and `imager`
// (0 left, 1 right): each imager sees its own grain.
cv::Mat ShadeIr(const IrSurface& surface, const scene::FrameDescription& frame, const Emitter& emitter,
                const DotPattern& pattern, const std::vector<double>& reflectance, double speckle_contrast,
                uint64_t seed, int imager);

struct IrPair {
    cv::Mat left, right;  // CV_8U
};
// The pair's exposure, a gain on radiance: the auto exposure puts the left image's 98th
// percentile (of its lit pixels) at kIrTargetDn (active_stereo.cpp), times ir_exposure; both
// imagers share it, as the D4's do.
double IrExposureGain(const cv::Mat& left_radiance, const scene::StereoModel& model);
// One imager's 8-bit image (imager 0 left, 1 right: their noise streams differ): radiance times
// `gain`, clipped at full scale, with shot and read noise (model's full well and read noise).
cv::Mat ExposeIr(const cv::Mat& radiance, double gain, const scene::StereoModel& model, uint64_t seed, int imager);

// Depth on the left imager's grid (CV_32F metres, 0 = none) and why a pixel has none.
StereoDepthResult MatchIrPair(const IrPair& ir, const StereoDepthParams& params);

}  // namespace berrysynth::renderer
