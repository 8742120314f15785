// A berrysynth dataset as the estimator sees it: one crop and one label per usable fruit.
// Read from disk with the project's dataset reader, exactly as a user's training code would.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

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
};

// Reads the dataset (exporters::ReadDataset: a stopped run's finished frames where there is no
// annotations.json yet) and every frame's images; throws Error naming the file on
// a missing or unreadable image. Frames are decoded on `threads` threads; the result does not
// depend on the thread count.
SampleSet LoadSampleSet(const std::filesystem::path& dataset_dir, const ModelConfig& config,
                        const SampleFilter& filter, int threads, LoadStats* stats = nullptr);

// HWC crop (MakeCrop) into CHW floats.
void CropToChw(const cv::Mat& crop, float* out);

}  // namespace berrysynth::estimator
