// The deployment path: one RGB(-D) frame from a camera, a detector's boxes, stem-to-tip out.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "estimator/orientation_model.h"
#include "scene/camera.h"

namespace berrysynth::estimator {

// One COCO-style detection (the "results" format: image_id, category_id, bbox, score).
struct Detection {
    int64_t id = 0;  // 0 when the file has none
    int64_t image_id = 0;
    int category_id = 1;
    double score = 1;
    std::array<double, 4> bbox{};  // x, y, w, h, pixels
};

// A JSON list of detections, or a COCO object whose "annotations" holds them. Throws Error (bad
// input) naming the file and the entry on a missing or malformed bbox.
std::vector<Detection> ReadDetectionsJson(const std::filesystem::path& path);

struct BoxPrediction {
    Detection detection;
    Eigen::Vector3d stem_to_tip = Eigen::Vector3d::UnitZ();  // camera frame, unit
    double azimuth_deg = 0, elevation_deg = 0;
    bool depth_reference = false;  // rgbd: a valid depth was found in the box's central half
};

// `depth_m` (CV_32F, metres, 0 invalid) is needed for rgbd models and ignored otherwise.
// Boxes of zero size or entirely outside the image throw Error (bad input).
std::vector<BoxPrediction> PredictBoxes(const OrientationModel& model, const cv::Mat& bgr8,
                                        const cv::Mat& depth_m,
                                        const std::vector<Detection>& detections,
                                        const scene::CameraIntrinsics& camera);

std::string BoxPredictionsToJson(const std::vector<BoxPrediction>& predictions);

}  // namespace berrysynth::estimator
