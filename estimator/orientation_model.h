// A trained (or fresh) orientation estimator and everything eval and predict need to use it:
// its configuration, the training set's azimuth/elevation coverage and camera, training facts.
// One file on disk (torch::serialize archive: the parameters plus a JSON metadata string).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "estimator/model_config.h"
#include "estimator/sample_set.h"
#include "scene/camera.h"
#include "scene/orientation.h"

namespace berrysynth::estimator {

// Counts of training labels over scene's azimuth x elevation grid (scene/orientation.h), the
// grid `berrysynth stats` reports coverage on. A model file keeps these counts. Files saved before
// the grid was shared load as before: their bins differ only in that an azimuth exactly on an
// edge (-180 + 10k) was counted in the bin above the edge rather than below it.
struct Coverage {
    static constexpr int kAzimuthBins = scene::kAzimuthBins;
    static constexpr int kElevationBins = scene::kElevationBins;
    std::vector<int64_t> counts = std::vector<int64_t>(kAzimuthBins * kElevationBins, 0);

    void Add(double azimuth_deg, double elevation_deg);
    int64_t Count(int azimuth_bin, int elevation_bin) const;
    int64_t Total() const;
};

struct ModelInfo {
    ModelConfig config;
    SampleFilter filter;
    Coverage coverage;               // of the training split
    scene::CameraIntrinsics camera;  // of the training set: predict's default intrinsics
    std::string dataset;             // the training dataset's path as given
    std::string init;                // the model whose weights the training began from ("": fresh)
    uint64_t seed = 0;
    int64_t train_samples = 0, val_samples = 0;
    int epochs_run = 0, best_epoch = 0;
    double best_val_loss = 0, best_val_mean_deg = 0;
    double train_seconds = 0;
};

class OrientationModel {
  public:
    // Fresh weights from torch::manual_seed(seed): the same seed gives the same network.
    OrientationModel(const ModelConfig& config, uint64_t seed);
    OrientationModel(OrientationModel&&) noexcept;
    OrientationModel& operator=(OrientationModel&&) noexcept;
    ~OrientationModel();

    // Throws Error (bad input) if the file is missing, unreadable or no berrysynth model.
    static OrientationModel Load(const std::filesystem::path& path);
    // Throws Error (I/O) if the file cannot be written.
    void Save(const std::filesystem::path& path) const;

    const ModelInfo& info() const { return info_; }
    ModelInfo& info() { return info_; }
    const ModelConfig& config() const { return info_.config; }
    int64_t ParameterCount() const;

    // Unit orientations in the network's frame for n CHW crops (SampleSet layout), in batches of
    // batch_size, with the current number of torch threads. Deterministic.
    std::vector<Eigen::Vector3d> PredictNetworkFrame(const float* chw, size_t n,
                                                     size_t batch_size = 64) const;
    // Camera-frame orientations of every sample of `set` (undoing the ray frame).
    std::vector<Eigen::Vector3d> Predict(const SampleSet& set, size_t batch_size = 64) const;

    struct Impl;
    Impl& impl() const { return *impl_; }

  private:
    explicit OrientationModel(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
    ModelInfo info_;
};

// Runtime settings (reference/estimator.md): glibc malloc keeps activation buffers instead of
// returning them to the kernel after each op (2-7x faster here), and a deliberate torch thread
// count. Call before the first tensor; later calls only change the thread count.
void ConfigureRuntime(int threads);
void SetTorchThreads(int threads);
int TorchThreads();

}  // namespace berrysynth::estimator
