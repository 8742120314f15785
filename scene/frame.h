// One frame, fully decided: what the renderer draws and the exporters label. No randomness
// remains here; Sample() in sampler.h is the only place that draws random numbers.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "scene/asset_library.h"
#include "scene/camera.h"
#include "scene/camera_presets.h"

namespace berrysynth::scene {

enum class Category { kFruit = 1, kLeaf = 2, kPeduncle = 3, kGround = 100 };

struct Instance {
    std::shared_ptr<const Asset> asset;
    Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
    uint16_t instance_id = 0;  // value in instances/*.png, 1..65535
    Category category = Category::kFruit;
};

struct Light {
    bool directional = true;
    Eigen::Vector3d direction_world{0, 0, -1};  // directional: unit, the way the light travels
    Eigen::Vector3d position_world{0, 0, 1};     // point
    Eigen::Vector3f radiance{1, 1, 1};          // linear RGB times intensity
};

struct FrameDescription {
    int64_t frame_index = 0;
    uint64_t seed = 0;
    CameraIntrinsics camera;
    Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
    Eigen::Vector3f background{0, 0, 0};  // linear RGB
    Eigen::Vector3f ambient_sky{0, 0, 0};
    Eigen::Vector3f ambient_ground{0, 0, 0};
    std::vector<Light> lights;
    std::vector<Instance> instances;
    // Set when the depth goes through the RealSense stereo model (sensor.depth_noise): the depth
    // is then measured from the depth imager's pose, world_from_camera * ColorFromDepth().
    struct StereoDepth {
        RealSenseCamera camera;     // baseline, colour-depth offset
        CameraIntrinsics stream;    // the depth stream's intrinsics (rectified, no distortion)
        DepthAlignment alignment = DepthAlignment::kAlignedToColor;
    };
    std::optional<StereoDepth> stereo_depth;
};

// The OpenCV camera (x right, y down, z forward) at `eye` looking at `target` with `up` up.
Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                         const Eigen::Vector3d& up);

}  // namespace berrysynth::scene
