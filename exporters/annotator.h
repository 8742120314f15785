// Labels one rendered frame: masks, boxes, visibility, keypoints and the fruit's pose, all
// computed from the buffers that are written to disk, so that every label agrees with them.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "exporters/dataset.h"
#include "renderer/rendered_frame.h"
#include "scene/frame.h"

namespace berrysynth::exporters {

inline constexpr double kDepthUnitM = 0.001;
// A keypoint is visible when the first surface on its ray lies within this distance of it.
inline constexpr double kKeypointDepthToleranceM = 0.005;

// Depth in metres (0 = none) to the 16-bit file encoding (0 = none, also for depth beyond 65535
// units: DATASET.md forbids saturating).
cv::Mat QuantiseDepth(const cv::Mat& depth_m, double unit_m);

// DATASET.md's geometric flag rule: whether the first surface on the keypoint's ray belongs to
// the instance `id` or its own part `part_id` (a fruit's peduncle, a peduncle's fruit; 0: none)
// and lies within kKeypointDepthToleranceM of the point along the ray.
bool SeenFirst(const renderer::KeypointHit& hit, uint16_t id, uint16_t part_id);

// The COCO keypoint of a colour-camera-frame point: its projection with im.camera (distortion
// included) and its flag: 0 outside the image, else 2 when `seen_first`, 1 otherwise. Flags
// never depend on the sensor's depth. Used by the annotator and the validator alike.
Keypoint MakeKeypoint(const ImageRecord& im, const Eigen::Vector3d& p_cam, bool seen_first);

// A row-major 4x4 transform (DATASET.md) and back.
std::array<double, 16> RowMajor(const Eigen::Isometry3d& t);
Eigen::Isometry3d FromRowMajor(const std::array<double, 16>& m);

// visib_fract (DATASET.md): a fruit's visible pixels over those of its amodal mask (0 when none
// is visible).
double VisibleFraction(int64_t visible_px, int64_t amodal_px);
// area_amodal (DATASET.md): the pixels of the amodal mask, the silhouette `s` of the fruit alone
// united with the fruit's visible pixels (inside `visible_box`) in the instance map.
int64_t AmodalArea(const cv::Mat& instance_ids, uint16_t instance_id, const cv::Rect& visible_box,
                   const renderer::Silhouette& s);
// The visib_fract of each fruit instance of a rendered frame, in instance order (0 for a fruit
// that shows no pixel): what fruit[].occlusion targets are checked against.
std::vector<double> FruitVisibleFractions(const scene::FrameDescription& frame,
                                          const renderer::RenderedFrame& rendered);

FrameRecord Annotate(const scene::FrameDescription& frame, const renderer::RenderedFrame& rendered);

}  // namespace berrysynth::exporters
