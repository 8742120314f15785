// Intel RealSense D415 / D435 / D455 presets and loading a real unit's calibration.
//
// Every number is derived in camera_presets.cpp from reference/camera_and_formats.md §1 (source
// tags there). Presets are nominal: a real unit differs by a few percent (Intel: ±3° FOV), so
// emulating one specific camera means loading its `rs-enumerate-devices -c` values with
// LoadIntrinsicsFile().
//
// Frames: the depth stream is registered to the left IR imager; its optical frame (OpenCV: x
// right, y down, z forward) is the camera's reference frame. The right imager sits at
// +baseline_m along that x axis.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scene/camera.h"

namespace berrysynth::scene {

enum class RealSenseStream { kColor, kDepth };
std::string RealSenseStreamName(RealSenseStream stream);  // "color", "depth"

// Per-model stereo facts, the same at every resolution.
struct RealSenseCamera {
    std::string name;  // "d415", "d435", "d455"
    double baseline_m = 0.05;
    // The colour imager's optical centre in the depth (left IR) optical frame; rotation nominally
    // identity. D415/D435: x = -0.015 (colour left of the depth origin), D455: x = +0.059.
    Eigen::Vector3d color_in_depth_m = Eigen::Vector3d::Zero();
    int disparity_search_px = 126;  // the D4 ASIC's fixed search range: Min-Z = f·B / 126
    // The IR pattern projector (active stereo, renderer/active_stereo.h): its field of
    // projection, the number of dots in it, and its optical centre in the depth frame (it
    // projects along the depth frame's +z). Sources in camera_presets.cpp.
    double projector_hfov_deg = 86, projector_vfov_deg = 57;
    int projector_dots = 5000;
    Eigen::Vector3d projector_in_depth_m = Eigen::Vector3d(0.025, 0, 0);
    double max_range_m = 10.0;
    double depth_unit_m = 0.001;  // metres per Z16 unit (librealsense default depth units)

    // Maps colour-frame points into the depth frame: world_from_color = world_from_depth *
    // DepthFromColor().
    Eigen::Isometry3d DepthFromColor() const;
    Eigen::Isometry3d ColorFromDepth() const { return DepthFromColor().inverse(); }
    // The right IR imager: world_from_right = world_from_depth * DepthFromRightImager().
    Eigen::Isometry3d DepthFromRightImager() const;
    // Nearest measurable depth for a depth stream of focal length fx_px (metres).
    double MinZM(double fx_px) const { return fx_px * baseline_m / disparity_search_px; }
};

// How the depth image is delivered (spec sensor.depth_alignment): reprojected into the colour
// stream's pixel grid (librealsense's rs2::align to colour, what users usually record) or as
// the depth imager's own stream.
enum class DepthAlignment { kAlignedToColor, kDepth };
std::string DepthAlignmentName(DepthAlignment alignment);  // "aligned_to_color", "depth"

// One camera with both streams chosen.
struct RealSensePreset {
    RealSenseCamera camera;
    CameraIntrinsics color;  // inverse Brown-Conrady with zero coefficients
    CameraIntrinsics depth;  // Brown-Conrady with zero coefficients (rectified)
    double MinZM() const { return camera.MinZM(depth.fx); }
};

// "d415", "d435", "d455".
std::vector<std::string> RealSenseCameraNames();

class Rng;
// One unit of the preset's model as the factory calibrated it: the colour stream's focal
// lengths, principal point and distortion, and the colour imager's offset from the depth origin,
// drawn from the unit-to-unit spread of real units' published calibrations
// (docs/calibration-spread.md gives the figures and their sources). The depth stream stays
// nominal: no spread of it was found.
RealSensePreset DrawRealSenseUnit(const RealSensePreset& nominal, Rng& rng);
// Width x height pairs every camera and stream offers here: 640x480, 848x480, 1280x720.
std::vector<std::pair<int, int>> RealSenseResolutions();

// Lookups are case-insensitive ("D435" works); nullopt for an unknown camera or resolution.
std::optional<RealSenseCamera> FindRealSenseCamera(std::string_view camera);
std::optional<CameraIntrinsics> FindRealSenseIntrinsics(std::string_view camera,
                                                        RealSenseStream stream, int width,
                                                        int height);
// Both streams at one resolution, or each at its own (D435's SDK default is colour 640x480 with
// depth 848x480).
std::optional<RealSensePreset> FindRealSensePreset(std::string_view camera, int width, int height);
std::optional<RealSensePreset> FindRealSensePreset(std::string_view camera, int color_width,
                                                   int color_height, int depth_width,
                                                   int depth_height);

// What is wrong with a camera, phrased for a user ("fx must be positive ..."), or nullopt.
// Checks size, focal lengths, the principal point (inside [-0.5, W - 0.5]) and that the
// distortion neither folds the image nor leaves part of it unreachable by a ray.
std::optional<std::string> IntrinsicsProblem(const CameraIntrinsics& k);

// Reads one stream's calibration from a librealsense-style file, JSON or YAML (JSON is YAML).
// Either the stream's map itself or a map with "color" and "depth" entries (`stream` picks):
//
//   {"width": 848, "height": 480, "ppx": 424.3, "ppy": 241.3, "fx": 421.9, "fy": 421.9,
//    "model": "Brown Conrady", "coeffs": [0, 0, 0, 0, 0], "name": "my_d435_depth"}
//
// The keys are rs2_intrinsics' fields (what `rs-enumerate-devices -c` prints). `model` takes
// librealsense's spellings ("None", "Brown Conrady", "Inverse Brown Conrady", "Modified Brown
// Conrady", RS2_DISTORTION_*) or berrysynth's (none, brown_conrady, inverse_brown_conrady); it
// defaults to the stream's usual model (colour inverse, depth plain). `name` is optional.
// Throws Error (bad input) with "file:line:col: problem" for anything wrong.
CameraIntrinsics LoadIntrinsicsFile(const std::filesystem::path& file, RealSenseStream stream);
// The same from text; `file` only names the source in messages.
CameraIntrinsics ParseIntrinsics(const std::string& text, const std::filesystem::path& file,
                                 RealSenseStream stream);

}  // namespace berrysynth::scene
