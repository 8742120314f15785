// A berrysynth dataset as the estimator sees it: one crop and one label per usable fruit.
// Read from disk with the project's dataset reader, exactly as a user's training code would.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "estimator/crop.h"
#include "estimator/model_config.h"
#include "exporters/dataset.h"
#include "scene/camera.h"

namespace berrysynth::estimator {

// Which fruit annotations become samples. Heavily occluded or tiny berries carry little
// orientation signal; the paper's crops are of detected, mostly visible berries.
struct SampleFilter {
    double min_visib_fract = 0.3;
    int64_t min_area_px = 100;
};

struct Sample {
    int64_t image_id = 0, annotation_id = 0;
    int64_t frame_index = 0;
    std::array<int, 4> bbox{};
    Eigen::Vector3d stem_to_tip = Eigen::Vector3d::UnitZ();  // label, camera frame, unit
    // ray_from_camera of the crop centre (crop.h RayFromCamera); identity unless ray_frame.
    Eigen::Matrix3d ray_from_camera = Eigen::Matrix3d::Identity();
    double azimuth_deg = 0, elevation_deg = 0;  // of stem_to_tip
    double visib_fract = 1;
};

// Where the depth channel's zero comes from (crop.h MedianReferenceDepthM).
enum class DepthReference {
    kBox,        // the median valid depth in the box's central half: all a detector's box gives
    kFruitMask,  // the median over the fruit's own pixels in the box (the ground-truth mask)
};
std::string DepthReferenceName(DepthReference reference);  // "box", "mask"
DepthReference ParseDepthReference(const std::string& name);  // the CLI checks the name

// How LoadSampleSet cuts each fruit's crop from its ground truth. Training uses the
// annotations' boxes with either reference (train --depth-reference); eval measures the
// deployment path: kBox, as predict has nothing else, and jittered boxes.
struct BoxOptions {
    DepthReference depth_reference = DepthReference::kFruitMask;
    double jitter = 0;  // JitterBox's fraction; 0 keeps the annotation's box
    uint64_t jitter_seed = 1;
};

// A detector's imprecision, deterministically: each edge of `bbox` ([x, y, w, h], DATASET.md)
// moved by fraction * U(-1, 1) times the box's width (left, right edges) or height (top, bottom).
// The four draws depend on (seed, annotation_id) alone, not on the fraction, so that a larger
// fraction moves the same edges the same way, further. fraction is in [0, 0.5).
std::array<double, 4> JitterBox(const std::array<int, 4>& bbox, double fraction, uint64_t seed,
                                int64_t annotation_id);

struct SampleSet {
    ModelConfig config;
    std::vector<Sample> samples;
    // samples.size() crops, each channels x size x size floats (CHW), in the order of samples.
    std::vector<float> pixels;
    // samples.size() masks of size x size bytes, 1 on the fruit's own pixels (MakeMaskCrop), for
    // augmentation; empty when the set comes from a detector's boxes.
    std::vector<uint8_t> masks;
    scene::CameraIntrinsics camera;  // of the first frame (for predict's default intrinsics)

    int Channels() const { return ChannelCount(config.modality); }
    size_t FloatsPerSample() const {
        return static_cast<size_t>(Channels()) * config.crop.input_size_px *
               config.crop.input_size_px;
    }
    const float* Pixels(size_t i) const { return pixels.data() + i * FloatsPerSample(); }
    // The crop as MakeCrop made it (HWC), for figures.
    cv::Mat CropImage(size_t i) const;
};

struct LoadStats {
    int64_t frames = 0, fruit = 0, kept = 0;
    int64_t dropped_visibility = 0, dropped_area = 0;
    double seconds = 0;
    std::optional<exporters::RunProgress> unfinished;  // a stopped run: its finished frames only

    // Adds another dataset's counts and time (train on several); `unfinished` stays this one's.
    void AddCounts(const LoadStats& other) {
        frames += other.frames, fruit += other.fruit, kept += other.kept;
        dropped_visibility += other.dropped_visibility, dropped_area += other.dropped_area;
        seconds += other.seconds;
    }
};

// Reads the dataset (exporters::ReadDataset: a stopped run's finished frames where there is no
// annotations.json yet) and every frame's images; throws Error naming the file on
// a missing or unreadable image. Frames are decoded on `threads` threads; the result does not
// depend on the thread count.
SampleSet LoadSampleSet(const std::filesystem::path& dataset_dir, const ModelConfig& config,
                        const SampleFilter& filter, const BoxOptions& boxes, int threads,
                        LoadStats* stats = nullptr);

// Appends `more` (crops of the same configuration) to `set`, for training on several datasets:
// its frame indices are moved past `set`'s, so that the validation split still holds out whole
// frames. `set` keeps its camera; it keeps masks only if both have them.
void AppendSampleSet(SampleSet& set, SampleSet&& more);

// HWC crop (MakeCrop) into CHW floats.
void CropToChw(const cv::Mat& crop, float* out);

// The one path from a box to the network's input, shared by train, eval and predict: the crop of
// SquareCropWindow(bbox) (MakeCrop) as CHW floats into `chw`, with depth relative to
// MedianReferenceDepthM over the box rounded to whole pixels: over the fruit's own pixels when
// `instances` is given, over the box's central half when it is null. Sets
// sample.ray_from_camera when config.ray_frame.
struct BoxCrop {
    CropWindow window;
    bool depth_reference = false;  // rgbd: a reference depth was found
};
BoxCrop CropBox(const cv::Mat& bgr8, const cv::Mat& depth_m, const cv::Mat* instances,
                int instance_id, const std::array<double, 4>& bbox,
                const scene::CameraIntrinsics& camera, const ModelConfig& config, Sample& sample,
                float* chw);

}  // namespace berrysynth::estimator
