// A berrysynth dataset as plain data: what annotations.json holds (DATASET.md), written by
// the writer and read back by the reader, so the two compare equal field by field.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "exporters/rle.h"
#include "scene/camera.h"

namespace berrysynth::exporters {

// Annotation ids are frame_index * kAnnotationIdStride + k + 1: stable under sharding and resume.
inline constexpr int64_t kAnnotationIdStride = 10000;
inline constexpr int kFormatVersion = 2;  // DATASET.md "Format version 2"

struct Keypoint {
    double u = 0, v = 0;
    int visibility = 0;  // 2 visible, 1 in the image but hidden, 0 outside (u = v = 0)
    bool operator==(const Keypoint&) const = default;
};

struct FruitLabel {
    std::array<double, 3> stem_to_tip{};
    std::array<double, 3> stem_to_tip_world{};
    double azimuth_deg = 0, elevation_deg = 0;
    std::array<double, 3> stem_cam{}, tip_cam{};
    std::array<double, 9> cam_R_m2c{};  // row-major
    std::array<double, 3> cam_t_m2c{};  // millimetres
    std::array<double, 3> model_size_m{};  // model-frame bounding box extents
    std::string asset;
    double length_m = 0, width_m = 0;
    std::vector<std::pair<std::string, std::string>> labels;  // more `fruit` keys (shape, ...)
    std::vector<std::pair<std::string, double>> numbers;      // numeric `fruit` keys
    bool operator==(const FruitLabel&) const = default;
};

// A peduncle annotation's own keys (DATASET.md version 2).
struct PeduncleLabel {
    int64_t fruit_annotation_id = 0;  // its fruit's annotation; 0: the fruit shows no pixel
    double picking_offset_m = 0;
    std::array<double, 3> peduncle_axis{};  // unit, camera frame, calyx towards end
    std::array<double, 3> calyx_cam{}, picking_point_cam{};  // metres, camera frame
    bool operator==(const PeduncleLabel&) const = default;
};

struct AnnotationRecord {
    int64_t id = 0;
    int64_t image_id = 0;
    int category_id = 1;
    int instance_id = 0;
    Rle segmentation;
    int64_t area = 0;
    std::array<int, 4> bbox{};         // x, y, w, h of the visible mask
    std::array<int, 4> bbox_amodal{};  // of the unoccluded silhouette inside the image
    int64_t area_amodal = 0;           // its pixel count; 0 when not recorded (format version 1)
    double visib_fract = 0;            // area / area_amodal
    std::vector<Keypoint> keypoints;  // a fruit's stem, tip; a peduncle's calyx, picking_point, end
    std::optional<FruitLabel> fruit;
    std::optional<PeduncleLabel> peduncle;
    bool operator==(const AnnotationRecord&) const = default;
};

// One id of the instance map (images[].instances).
struct InstanceRecord {
    int instance_id = 0;
    int category_id = 0;
    int fruit_instance_id = 0;  // a peduncle's fruit; 0 otherwise
    bool operator==(const InstanceRecord&) const = default;
};

struct ImageRecord {
    int64_t id = 0;  // frame_index + 1
    std::string file_name, depth_file_name, instances_file_name;
    int width = 0, height = 0;
    double depth_unit_m = 0.001;
    std::string depth_model = "ideal";  // "ideal" or "realsense_stereo" (noise, holes)
    int64_t frame_index = 0;
    uint64_t seed = 0;
    scene::CameraIntrinsics camera;
    std::array<double, 16> world_from_camera{};  // row-major
    // "aligned_to_color": the depth image shares the colour camera's pixel grid; "depth": it is
    // the depth imager's own stream, described by depth_camera and color_from_depth (row-major).
    std::string depth_alignment = "aligned_to_color";
    std::optional<scene::CameraIntrinsics> depth_camera;
    std::array<double, 16> color_from_depth{};
    // Each per-frame value drawn from a distribution, by override path, in the order drawn.
    std::vector<std::pair<std::string, double>> draws;
    // Every id in the instance map, ascending (empty in format version 1).
    std::vector<InstanceRecord> instances;
    bool operator==(const ImageRecord&) const = default;
};

struct FrameRecord {
    ImageRecord image;
    std::vector<AnnotationRecord> annotations;
    bool operator==(const FrameRecord&) const = default;
};

struct DatasetInfo {
    std::string description = "berrysynth synthetic strawberry dataset";
    std::string generator;
    std::string date_created;
    uint64_t seed = 0;
    std::string scene_spec_sha256;
    int format_version = kFormatVersion;
    bool operator==(const DatasetInfo&) const = default;
};

// How far a run got that stopped before writing annotations.json (DATASET.md "Layout").
struct RunProgress {
    int64_t finished = 0;     // frames committed to the run's journal
    int64_t frame_count = 0;  // frames the run renders
    bool operator==(const RunProgress&) const = default;
};

struct Dataset {
    DatasetInfo info;
    std::vector<FrameRecord> frames;
    // Set when read from a stopped run's journal: `frames` are its finished frames only.
    std::optional<RunProgress> unfinished;
    bool operator==(const Dataset&) const = default;
};

// File names inside a dataset folder (DATASET.md "Layout").
std::string FrameStem(int64_t frame_index);

}  // namespace berrysynth::exporters
