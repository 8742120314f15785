// Evaluation of a model on a dataset: per-fruit errors, their summary, inference speed, and the
// files of DATASET.md "Estimator files" plus the paper's three figures.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "estimator/angle_metrics.h"
#include "estimator/orientation_model.h"
#include "estimator/sample_set.h"

namespace berrysynth::estimator {

struct SpeedReport {
    // Network time for one crop already in memory (tensor in, unit vector out): the median over
    // repeated single-crop calls, with one torch thread (fastest at batch 1,
    // reference/estimator.md).
    double ms_per_sample_batch1 = 0;
    int threads_batch1 = 1;
    double samples_per_s_batch64 = 0;  // with threads_batch64 torch threads
    int threads_batch64 = 1;
};

// Leaves the torch thread count at threads_batch64.
SpeedReport MeasureSpeed(const OrientationModel& model, const SampleSet& set, int threads_batch64);

// visib_fract bins of Evaluation::by_visibility: [0, 0.5), [0.5, 0.7), [0.7, 0.9), [0.9, 1].
inline constexpr std::array<double, 5> kVisibilityEdges{0, 0.5, 0.7, 0.9, 1};

// The error through the deployment path with the set's boxes jittered (JitterBox).
struct JitteredError {
    double jitter = 0;
    uint64_t seed = 0;
    ErrorSummary summary;
};

struct Evaluation {
    std::vector<Eigen::Vector3d> predicted;  // camera frame, unit, one per sample
    std::vector<double> errors_deg;
    ErrorSummary summary;
    // Fruit whose azimuth/elevation bin held no training label (held-out orientations, or
    // ones the training set just missed), and the others.
    ErrorSummary uncovered, covered;
    // By the fruit's visib_fract, in the bins of kVisibilityEdges (occlusion by leaves).
    std::array<ErrorSummary, kVisibilityEdges.size() - 1> by_visibility;
    SpeedReport speed;
    // What the caller read the set with, for metrics.json: the fruit the model's filter dropped,
    // the depth reference, and the error with jittered boxes.
    LoadStats load;
    DepthReference depth_reference = DepthReference::kBox;
    std::vector<JitteredError> jittered;
};

Evaluation Evaluate(const OrientationModel& model, const SampleSet& set, int threads);

// The error with the dataset's boxes jittered by each fraction, `boxes` otherwise kept: the
// dataset is read again for each (`load_threads` decode), with the model's crop and filter.
std::vector<JitteredError> EvaluateJittered(const OrientationModel& model,
                                            const std::filesystem::path& dataset_dir,
                                            const BoxOptions& boxes,
                                            const std::vector<double>& fractions,
                                            int load_threads);

// DIR/predictions.json, DIR/metrics.json, DIR/error_histogram.png, DIR/error_map.png,
// DIR/best_worst.png. Creates DIR; throws Error (I/O) when a file cannot be written.
void WriteEvaluation(const std::filesystem::path& dir, const OrientationModel& model,
                     const SampleSet& set, const Evaluation& evaluation,
                     const std::filesystem::path& dataset_dir);

}  // namespace berrysynth::estimator
