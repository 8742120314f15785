// The RealSense D4xx stereo depth model: what the camera would measure, given the ideal depth.
//
// Facts and formulas: reference/camera_and_formats.md §2. The depth stream is registered to the
// left IR imager; the right imager sits at +baseline along the optical x axis. For a left pixel
// (u, v) of ideal depth Z the disparity is d = f·B / Z, and its match in the right image lies at
// u − d. The model, in order, per pixel:
//
//   1. no surface (Z = 0)                                                        → 0
//   2. nearer than Min-Z: d > disparity_shift_px + disparity_search_px (126)     → 0
//   3. invalid band: u − d < 0 (the point lies outside the right image)          → 0
//   4. occlusion shadow: the right imager sees something nearer at u − d, by more than
//      lr_tolerance_px of disparity (left-right consistency). The right imager's disparity is the
//      left's mapped forward along the row (each surface lands at u − d; neighbours on one
//      surface cover the columns between them; the nearest wins), which needs no second cast.
//      A nearer surface that the left imager does not see itself is missed (a sliver between
//      two occluders)                                                             → 0
//   5. depth discontinuity (a second difference of disparity through the pixel above
//      edge_threshold_px): dropped with edge_dropout_probability, else, with
//      flying_pixel_probability, a random mix of the nearest and farthest disparity around it
//      ("flying pixel")
//   6. random speckle dropout; extra dropout on dark and on specular (saturated) pixels
//   7. disparity noise d' = d + N(0, s²), s = subpixel_px (× the dark / specular factors), then
//      quantised to disparity_step_px
//   8. d' outside [disparity_shift_px, disparity_shift_px + disparity_search_px], or
//      Z' = f·B / d' beyond max_range_m                                          → 0
//
// Output: CV_32F metres, 0 = invalid, the same grid as the input (not yet rounded to the depth
// unit: the exporter's 16-bit conversion does that). Every random draw comes from
// `seed` through scene::Rng, one independent stream per pixel, so a frame reproduces exactly and
// changing one probability does not reshuffle the noise of the other pixels.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

#include "scene/camera.h"
#include "scene/camera_presets.h"
#include "scene/frame.h"

namespace berrysynth::renderer {

// The camera's stereo geometry, and the settings that a spec may draw per frame
// (scene::StereoModel: their meaning and defaults).
struct StereoDepthParams : scene::StereoModel {
    bool enabled = true;   // false: the ideal depth comes back unchanged (spec `noise: none`)
    double fx_px = 433.0;  // the depth stream's focal length (the disparity's pixel unit)
    double baseline_m = 0.05;
    int disparity_search_px = 126;  // fixed at 126 px on the D4xx (§2.3)

    // Everything off: the model returns the ideal depth unchanged (spec `noise: none`).
    static StereoDepthParams Off();
    // Defaults above with the camera's geometry: fx of the depth stream, baseline, search range,
    // max range.
    static StereoDepthParams ForRealSense(const scene::RealSenseCamera& camera,
                                          const scene::CameraIntrinsics& depth_stream);
    // A frame's: its camera's geometry with the settings drawn for it.
    static StereoDepthParams ForFrame(const scene::FrameDescription::StereoDepth& stereo);
};

struct StereoDepthInput {
    cv::Mat left_depth_m;   // CV_32F, ideal z-depth of the left imager (depth stream); 0 = none
    cv::Mat color_bgr;      // optional CV_8UC3 seen from the left imager: dark/specular dropout
};

// Why a pixel has no depth (for tests and pictures).
enum class DepthInvalid : uint8_t {
    kValid = 0,
    kNoSurface,
    kBand,
    kOccluded,
    kEdge,
    kSpeckle,
    kDark,
    kSpecular,
    kTooNear,  // nearer than Min-Z (disparity beyond the search range)
    kTooFar,   // beyond max_range_m, or disparity below the shift
    // Active stereo's matcher (renderer/active_stereo.h):
    kNoMatch,  // no unique match (second peak) or the left-right check failed
    kTexture,  // too little texture in the window
    kScore,    // the match's window differs too much
};

struct StereoDepthResult {
    cv::Mat depth_m;  // CV_32F metres, 0 = invalid
    cv::Mat reason;   // CV_8U DepthInvalid per pixel
};

StereoDepthResult ApplyStereoDepthModel(const StereoDepthInput& input,
                                        const StereoDepthParams& params, uint64_t seed);

}  // namespace berrysynth::renderer
