// One frame, fully decided: what the renderer draws and the exporters label. No randomness
// remains here; Sample() in sampler.h is the only place that draws random numbers.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "scene/asset_library.h"
#include "scene/camera.h"
#include "scene/camera_presets.h"
#include "scene/category.h"
#include "scene/environment.h"

namespace berrysynth::scene {

// An instance's material over its mesh's (fruit[].material, foliage[].roughness): drawn per
// instance, so that instances share their asset's mesh and its upload. Unset: the mesh's.
struct MaterialOverride {
    std::optional<Eigen::Vector3f> color;  // linear RGB in place of the vertex colours
    Eigen::Vector3f tint{1, 1, 1};  // multiplies the colour (after `color`)
    std::optional<float> roughness, specular;
    // Light that enters the flesh and leaves elsewhere (fruit[].material.translucency,
    // fruit[].procedural.translucency), 0-1: 0 is opaque, the shading of a frame without any
    // translucent instance exactly; above 0 a softened terminator and light transmitted through
    // thin flesh (renderer/rasterizer.cpp, RayCaster::Begin).
    float translucency = 0;
};

struct Instance {
    std::shared_ptr<const Asset> asset;
    Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
    uint16_t instance_id = 0;  // value in instances/*.png, 1..65535
    Category category = Category::kFruit;
    uint16_t fruit_instance_id = 0;  // a peduncle: the fruit it holds (one of its own parts)
    double picking_offset_m = 0;     // a peduncle: its picking point's arc length from the calyx
    MaterialOverride material;
    // Drawn for this instance only, recorded in its annotation's `fruit` after the asset's own.
    std::vector<std::pair<std::string, double>> numbers;
};

// An annotated instance's keypoints in its model frame, in DATASET.md's order: a fruit's stem
// and tip, a peduncle's calyx, picking point (picking_offset_m along its centreline) and end;
// none for a fruit asset without an axis.
std::vector<Eigen::Vector3f> ModelKeypoints(const Instance& inst);
// Their names, as annotations.json's categories declare them: {"stem", "tip"} for a fruit,
// {"calyx", "picking_point", "end"} for a peduncle, none for other categories.
std::span<const char* const> KeypointNames(Category c);

// Lights a frame can have: the lighting shader's fixed arrays. A spec with more is refused.
inline constexpr int kMaxLights = 8;

struct Light {
    bool directional = true;
    Eigen::Vector3d direction_world{0, 0, -1};  // directional: unit, the way the light travels
    Eigen::Vector3d position_world{0, 0, 1};     // point
    Eigen::Vector3f radiance{1, 1, 1};          // linear RGB times intensity
    bool shadows = true;  // shadow rays from every pixel's surface (RayCaster::Begin)
};

// The colour camera's response, drawn per frame (renderer/color_sensor.h applies it).
struct ColorSensor {
    // Exposure times white balance: per-channel linear gains, applied in the raster pass before
    // the values clip, as a camera's analogue gain is.
    Eigen::Vector3f gain_rgb{1, 1, 1};
    float vignetting = 0;         // fraction of the light lost at the image corner (r^2 fall-off)
    float full_well_e = 0;        // electrons at full scale; 0: no shot or read noise
    float read_noise_e = 0;       // read noise standard deviation, electrons
    // Defocus (thin lens): the entrance pupil's diameter (focal length / f-number; 0: a pinhole,
    // all in focus) and the distance in focus, along the optical axis.
    float aperture_m = 0;
    float focus_distance_m = 0.3f;
};

// The stereo depth model's settings that a spec may draw per frame (sensor.stereo; their
// meaning: renderer/stereo_depth.h, whose params extend this). The defaults model a
// well-calibrated D4xx; max_range_m is the camera preset's unless the spec sets it.
struct StereoModel {
    // Noise in disparity. 0.08 px: Intel's recommended subpixel RMS for a well-calibrated unit
    // (librealsense issue #3904); σ_Z = Z²·s / (f·B) follows.
    double subpixel_px = 0.08;
    // The D4's disparity has 5 fractional bits: librealsense src/proc/disparity-transform.cpp
    // ("fractional_bits = 5", the Disparity32 unit is 1/32 px). 0: no quantisation.
    double disparity_step_px = 1.0 / 32;
    // Min-Z = f·B / (shift + search); the search range is the camera's (§2.3).
    double disparity_shift_px = 0;
    double max_range_m = 10.0;

    bool invalid_band = true;
    bool occlusion = true;
    // The right image must see something nearer by this much disparity to count as occluding:
    // below a pixel a block matcher cannot tell the two surfaces apart anyway (our choice).
    double lr_tolerance_px = 1.0;

    // Discontinuities: the largest |d(-1) - 2 d(0) + d(+1)| through a pixel (horizontal,
    // vertical, diagonal; px) above which it is an edge. Zero on any plane, so slanted ground
    // stays whole.
    double edge_threshold_px = 1.0;
    double edge_dropout_probability = 0.35;
    double flying_pixel_probability = 0.25;  // of the edge pixels that are not dropped

    double speckle_dropout_probability = 0.003;

    // Brightness (Rec. 601 luma of StereoDepthInput::color_bgr, 0-255) as a proxy for the IR
    // image's texture: the colour render is what we have, the IR render is not (our choice).
    double dark_luma = 20;  // at or below: dark
    double dark_dropout_probability = 0.3;
    double dark_subpixel_factor = 2.0;
    double specular_luma = 250;  // at or above: saturated highlight
    double specular_dropout_probability = 0.5;
    double specular_subpixel_factor = 3.0;

    // Active stereo only (renderer/active_stereo.h says what each does and where its default
    // comes from). The projector: its power (1: a dot's peak irradiance at 1 m equals that of
    // a light of intensity 1), its displacement from the camera's nominal emitter position
    // (m, depth frame) and tilt about the x and y axes, and which pseudo-random pattern.
    double emitter_power = 1.0;
    double emitter_offset_x_m = 0, emitter_offset_y_m = 0;
    double emitter_tilt_x_deg = 0, emitter_tilt_y_deg = 0;
    double pattern_seed = 0;  // floored to an integer
    // The IR imagers: exposure times the auto exposure's, full well and read noise (electrons).
    double ir_exposure = 1.0;
    double ir_full_well_e = 9000;
    double ir_read_noise_e = 4;
    // The laser dots' speckle: each imager sees its own grain (the imagers are 50 mm apart), a
    // dot's irradiance times max(0, 1 + c N(0, 1)) per pixel. 0.2 matches Intel's depth RMS
    // (renderer/active_stereo.cpp says how it was chosen).
    double speckle_contrast = 0.2;
    // The matcher (OpenCV StereoSGBM) and the D4 post-processing controls, named as
    // librealsense's advanced mode names them (STDepthControlGroup) in units of our own.
    double block_size_px = 9;            // the matching window's side, odd
    double second_peak_threshold = 10;   // %: the best cost must beat any other by this much
    double texture_difference_threshold = 6;  // DN
    double texture_count_threshold = 2;       // pixels of the window
    double score_threshold = 24;         // DN: the window's largest mean absolute difference
    double lr_agree_threshold = 1;       // px: left-right check
};

// The number keys of sensor.stereo, each with the field it sets and the depth models that read
// it, in the key table's order.
enum StereoModels : unsigned { kAnalyticStereo = 1, kActiveStereo = 2, kBothStereo = 3 };
struct StereoSetting {
    const char* key;
    double StereoModel::*field;
    unsigned models;  // StereoModels
};
std::span<const StereoSetting> StereoSettings();

struct FrameDescription {
    int64_t frame_index = 0;
    uint64_t seed = 0;
    CameraIntrinsics camera;
    Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
    Eigen::Vector3f background{0, 0, 0};  // linear RGB
    // Shown instead of `background` where nothing is hit, scaled to cover the image
    // (renderer/backdrop.h); loc: the spec's background.images, for errors in the file. The
    // other fields are the picture's augmentation (docs/scene-spec.md); their defaults leave
    // it as it is: covering the image, its centre cut out.
    struct BackgroundImage {
        std::filesystem::path file;
        FileLoc loc;
        double crop_scale = 1;  // times the scale that covers the image
        double crop_x = 0.5, crop_y = 0.5;  // the cut-out's place in what is left: 0 left/top
        bool flip_horizontal = false, flip_vertical = false;  // of the cut-out
        double brightness = 1, contrast = 1, saturation = 1, hue_deg = 0;
    };
    std::optional<BackgroundImage> background_image;
    // ambient.environment as drawn for the frame: where nothing is hit the panorama shows
    // instead of `background` (there is never a background_image with it), and it lights
    // surfaces instead of ambient_sky and ambient_ground.
    struct Environment {
        std::shared_ptr<const Panorama> panorama;
        double rotation_rad = 0;  // about world +Z: what the panorama shows at d is seen at R d
        float intensity = 1;      // scales its radiance, seen and as light
        float ambient = 1;        // ambient.intensity: scales its light on surfaces only
    };
    std::optional<Environment> environment;
    Eigen::Vector3f ambient_sky{0, 0, 0};
    Eigen::Vector3f ambient_ground{0, 0, 0};
    std::vector<Light> lights;  // the renderer lights and shadows the first kMaxLights
    std::optional<ColorSensor> color_sensor;  // absent: the shaded colour as it is
    RenderQuality quality;
    std::vector<Instance> instances;
    // Set when the depth goes through the RealSense stereo model (sensor.depth_noise): the depth
    // is then measured from the depth imager's pose, world_from_camera * ColorFromDepth().
    struct StereoDepth {
        RealSenseCamera camera;     // baseline, colour-depth offset, projector
        CameraIntrinsics stream;    // the depth stream's intrinsics (rectified, no distortion)
        DepthAlignment alignment = DepthAlignment::kAlignedToColor;
        StereoModel model;  // as drawn for this frame
        // The IR pair rendered and matched (renderer/active_stereo.h), else the analytic model
        // (renderer/stereo_depth.h).
        bool active = false;
        bool ir_images = false;  // active: keep the IR pair for the dataset (output.ir_images)
    };
    std::optional<StereoDepth> stereo_depth;
    // Every per-frame value drawn from a distribution, by its override path as sweeps name it
    // ("lights.0.intensity", "camera.look_at.eye.2"), in the order drawn (DATASET.md
    // images[].draws). Constants are not recorded; per-instance draws go with their instance.
    std::vector<std::pair<std::string, double>> draws;
};

// Whether an instance of the frame is translucent (MaterialOverride::translucency above 0): the
// ray cast and the lighting pass then carry the translucency's mask.
bool AnyTranslucent(const FrameDescription& frame);

// The OpenCV camera (x right, y down, z forward) at `eye` looking at `target` with `up` up.
Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                         const Eigen::Vector3d& up);

}  // namespace berrysynth::scene
