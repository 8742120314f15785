#include "estimator/trainer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "estimator/angle_metrics.h"
#include "estimator/orientation_model.h"
#include "scene/error.h"
#include "scene/orientation.h"

namespace berrysynth::estimator {
namespace {

// A toy set whose crops encode the label plainly: colour ramps along the label's image-plane
// direction, depth proportional to its z. Two crops per frame.
SampleSet ToySet(int n, uint64_t seed) {
    SampleSet set;
    set.config.modality = Modality::kRgbd;
    set.config.crop.input_size_px = 32;
    set.config.width = 0.0625;
    set.config.ray_frame = false;
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal;
    const int s = 32;
    set.pixels.resize(static_cast<size_t>(n) * set.FloatsPerSample());
    for (int i = 0; i < n; ++i) {
        Sample sample;
        sample.frame_index = i / 2;
        sample.image_id = sample.frame_index + 1;
        sample.annotation_id = i + 1;
        sample.stem_to_tip = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
        sample.azimuth_deg = scene::AzimuthDeg(sample.stem_to_tip);
        sample.elevation_deg = scene::ElevationDeg(sample.stem_to_tip);
        float* px = set.pixels.data() + i * set.FloatsPerSample();
        for (int v = 0; v < s; ++v) {
            for (int u = 0; u < s; ++u) {
                const double x = (u - 15.5) / 16, y = (v - 15.5) / 16;
                const double along = x * sample.stem_to_tip.x() + y * sample.stem_to_tip.y();
                px[0 * s * s + v * s + u] = static_cast<float>(along);
                px[1 * s * s + v * s + u] = static_cast<float>(-along);
                px[2 * s * s + v * s + u] = static_cast<float>(x * y);
                px[3 * s * s + v * s + u] =
                    static_cast<float>(sample.stem_to_tip.z() * (1 - x * x - y * y));
            }
        }
        set.samples.push_back(sample);
    }
    return set;
}

struct ToyRun {
    std::vector<EpochReport> epochs;
    std::vector<Eigen::Vector3d> predictions;
    ModelInfo info;
};

ToyRun TrainToy(const SampleSet& set, int threads, int epochs, bool mirror = false) {
    ConfigureRuntime(threads);
    ModelConfig config = set.config;
    config.mirror = mirror;
    OrientationModel model(config, 5);
    TrainOptions options;
    options.max_epochs = epochs;
    options.seed = 5;
    options.batch_size = 16;
    ToyRun run;
    Train(model, set, options, [&](const EpochReport& r) { run.epochs.push_back(r); });
    run.predictions = model.Predict(set);
    run.info = model.info();
    return run;
}

TEST(TrainerTest, LearnsTheToyAndKeepsTheBestEpoch) {
    const SampleSet set = ToySet(240, 1);
    const ToyRun run = TrainToy(set, 1, 6);
    ASSERT_EQ(run.epochs.size(), 6u);
    double best = 1e9;
    for (const EpochReport& r : run.epochs) best = std::min(best, r.val_loss);
    EXPECT_LT(best, run.epochs.front().val_loss);
    EXPECT_LT(run.epochs.back().train_loss, run.epochs.front().train_loss);
    EXPECT_EQ(run.info.best_val_loss, best);
    EXPECT_EQ(run.info.train_samples + run.info.val_samples, 240);
    EXPECT_EQ(run.info.val_samples, 24);  // 12 of 120 frames
    EXPECT_EQ(run.info.coverage.Total(), run.info.train_samples);
    for (const Eigen::Vector3d& p : run.predictions) EXPECT_NEAR(p.norm(), 1, 1e-6);
}

TEST(TrainerTest, MirrorTrainingMirrorsTheLabelsWithTheCrops) {
    // The toy's crops mirror as its labels do (x negated), so a mirror model learns it as well as
    // a plain one; with crops mirrored but labels not it could not learn x at all.
    const SampleSet set = ToySet(240, 1);
    const ToyRun plain = TrainToy(set, 1, 6), mirror = TrainToy(set, 1, 6, true);
    EXPECT_LT(mirror.info.best_val_loss, plain.epochs.front().val_loss);
    EXPECT_LT(mirror.info.best_val_loss, 1.3 * plain.info.best_val_loss);
    EXPECT_TRUE(mirror.info.config.mirror);
    for (const Eigen::Vector3d& p : mirror.predictions) EXPECT_NEAR(p.norm(), 1, 1e-6);
}

TEST(TrainerTest, AppendedSetsKeepTheirFramesApart) {
    SampleSet set = ToySet(10, 1);
    const size_t floats = set.pixels.size();
    AppendSampleSet(set, ToySet(6, 2));
    ASSERT_EQ(set.samples.size(), 16u);
    EXPECT_EQ(set.pixels.size(), floats * 16 / 10);
    EXPECT_EQ(set.samples[9].frame_index, 4);
    EXPECT_EQ(set.samples[10].frame_index, 5);  // the second set's frame 0
    EXPECT_EQ(set.samples[15].frame_index, 7);
    EXPECT_EQ(set.pixels[floats], ToySet(6, 2).pixels[0]);
    SampleSet empty;
    AppendSampleSet(empty, ToySet(6, 2));
    EXPECT_EQ(empty.samples.size(), 6u);
}

TEST(TrainerTest, OneThreadIsBitForBitReproducible) {
    const SampleSet set = ToySet(120, 2);
    const ToyRun a = TrainToy(set, 1, 2), b = TrainToy(set, 1, 2);
    ASSERT_EQ(a.epochs.size(), b.epochs.size());
    for (size_t e = 0; e < a.epochs.size(); ++e)
        EXPECT_EQ(a.epochs[e].val_loss, b.epochs[e].val_loss);
    for (size_t i = 0; i < a.predictions.size(); ++i)
        EXPECT_EQ(a.predictions[i], b.predictions[i]) << i;
}

TEST(TrainerTest, TwoThreadsAgreeToRounding) {
    // Not bit for bit guaranteed (oneDNN's reductions), but the same to float rounding here.
    const SampleSet set = ToySet(120, 2);
    const ToyRun a = TrainToy(set, 2, 2), b = TrainToy(set, 2, 2);
    double worst = 0;
    for (size_t i = 0; i < a.predictions.size(); ++i)
        worst = std::max(worst, (a.predictions[i] - b.predictions[i]).norm());
    RecordProperty("max_prediction_difference", std::to_string(worst));
    EXPECT_LT(worst, 1e-3);
    ConfigureRuntime(1);
}

TEST(TrainerTest, RefusesASetWithOneFrame) {
    SampleSet set = ToySet(2, 3);  // both crops in frame 0
    OrientationModel model(set.config, 1);
    EXPECT_THROW(Train(model, set, TrainOptions{}), Error);
}

}  // namespace
}  // namespace berrysynth::estimator
