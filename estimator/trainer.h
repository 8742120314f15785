// Training as in the paper: Adam on (1 - cos phi) / 2, a validation split, early stopping on the
// validation loss, the best epoch's weights kept.
//
// Deterministic for a seed: initial weights (torch::manual_seed), the split, the batch order and
// augmentation draw from the seed only. With one torch thread two runs give bit-identical models;
// with more, oneDNN's parallel reductions may differ in the last bits (measured: see
// tests/estimator/trainer_test.cpp), which early stopping can amplify into a different best epoch.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>

#include "estimator/orientation_model.h"
#include "estimator/sample_set.h"

namespace berrysynth::estimator {

// Optional augmentation of training crops (off by default, as in the paper). Each is drawn
// per sample and per epoch from the training seed.
struct Augmentation {
    bool enabled = false;
    double brightness = 0.2;  // colour scaled by U(1 - b, 1 + b)
    double hue = 0.05;     // each colour channel scaled by U(1 - h, 1 + h): a small hue/tint shift
    double noise = 0.03;   // Gaussian pixel noise, std in units of the sRGB range [0, 1]
    double jitter = 0.05;  // crop shifted by up to +-jitter of its side and scaled by 1 +- jitter
    // Probability that everything but the fruit's own pixels (SampleSet::masks) is repainted with
    // a random two-colour gradient plus noise: backgrounds the spec never rendered. Colour only;
    // depth stays as measured.
    double background = 0.5;
};

struct TrainOptions {
    int max_epochs = 60;
    int batch_size = 32;
    double learning_rate = 1e-3;
    double val_split = 0.1;  // fraction of frames (not crops) held out, so no frame is in both
    int patience = 8;        // stop after this many epochs without a lower validation loss
    // Halve the learning rate after this many epochs without improvement (0: never).
    int lr_patience = 3;
    uint64_t seed = 1;
    Augmentation augmentation;
    // Where the whole training state (weights, best weights, Adam's moments, the random
    // streams, the epoch counters) is written after every epoch, replaced atomically; empty:
    // nowhere. With `resume`, a checkpoint found there is continued: the epochs after it are
    // those an uninterrupted run would have made (bit for bit with one torch thread).
    std::filesystem::path checkpoint;
    bool resume = false;
};

struct EpochReport {
    int epoch = 0, max_epochs = 0;
    double train_loss = 0, val_loss = 0, val_mean_deg = 0;
    double learning_rate = 0;
    double seconds = 0, train_samples_per_s = 0;
    bool best = false;
};

// Trains `model` (fresh from OrientationModel(config, seed)) on `set`, reporting each epoch, and
// leaves it with the weights of the epoch of lowest validation loss. Fills model.info().
// A set too small to split (fewer than 2 frames with fruit) throws Error (bad input); so does a
// checkpoint to resume that another model configuration, set or option made. Returns the epochs
// taken from the checkpoint (0: started afresh); only the later ones are reported.
int Train(OrientationModel& model, const SampleSet& set, const TrainOptions& options,
          const std::function<void(const EpochReport&)>& on_epoch = {});

}  // namespace berrysynth::estimator
