// berrysynth train DATASET -o MODEL.pt: the paper's orientation estimator on a berrysynth dataset.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "estimator/orientation_model.h"
#include "estimator/sample_set.h"
#include "estimator/trainer.h"
#include "exporters/coco_json.h"
#include "scene/error.h"
#include "tools/commands.h"

namespace berrysynth::tools {
namespace {

// With --init the network is the given model's: a network option left out takes its value, one
// given with another value is refused (the weights would not fit, or the crops would differ).
void TakeNetworkOf(const estimator::ModelConfig& init, const std::string& path,
                   const CLI::App& sub, estimator::ModelConfig& c) {
    const auto take = [&](const char* option, auto& mine, const auto& theirs,
                          const std::string& shown) {
        if (sub.count(option) == 0) {
            mine = theirs;
        } else if (mine != theirs) {
            ThrowBadInput(path + ": the model to start from has " + option + " " + shown +
                          "; leave " + option + " out or train afresh without --init");
        }
    };
    const auto g = [](double v) {
        char text[32];
        std::snprintf(text, sizeof text, "%g", v);
        return std::string(text);
    };
    take("--modality", c.modality, init.modality, estimator::ModalityName(init.modality));
    take("--input-size", c.crop.input_size_px, init.crop.input_size_px,
         std::to_string(init.crop.input_size_px));
    take("--width", c.width, init.width, g(init.width));
    take("--margin", c.crop.margin, init.crop.margin, g(init.crop.margin));
    take("--dropout", c.dropout, init.dropout, g(init.dropout));
    take("--no-batch-norm", c.batch_norm, init.batch_norm, init.batch_norm ? "off" : "on");
    take("--camera-frame", c.ray_frame, init.ray_frame, init.ray_frame ? "off" : "on");
    c.crop.depth_scale_m = init.crop.depth_scale_m;
    c.crop.depth_clamp = init.crop.depth_clamp;
}

}  // namespace

Command AddTrainCommand(CLI::App& app) {
    struct Args {
        std::vector<std::string> datasets;
        std::string model, init, modality = "rgbd", depth_reference = "mask";
        estimator::ModelConfig config;
        estimator::TrainOptions train;
        estimator::SampleFilter filter;
        bool no_batch_norm = false, camera_frame = false, mirror = false, quiet = false,
             force = false;
        // One: on a shared machine two OpenMP threads collapse (reference/estimator.md: a train
        // step 211 -> 376 ms, measured here 250 -> 32 crops/s), and one is reproducible bit for
        // bit.
        int threads = 1;
    };
    auto args = std::make_shared<Args>();
    CLI::App* sub =
        app.add_subcommand(kEstimatorCommands[0].first, kEstimatorCommands[0].second);
    sub->add_option("dataset", args->datasets,
                    "Dataset folders (annotations.json, rgb/, depth/, instances/); several are "
                    "trained on as one set")
        ->required();
    sub->add_option("-o,--out", args->model, "Model file to write (.pt)")->required();
    sub->add_option("--modality", args->modality, "Input channels: rgb or rgbd")
        ->check(CLI::IsMember({"rgb", "rgbd"}))
        ->capture_default_str();
    sub->add_option("--epochs", args->train.max_epochs,
                    "Most epochs (early stopping may end sooner)")
        ->check(CLI::Range(1, 10000))
        ->capture_default_str();
    sub->add_option("--input-size", args->config.crop.input_size_px,
                    "Crop side in pixels, a multiple of 32")
        ->check(CLI::Range(32, 512))
        ->capture_default_str();
    sub->add_option("--width", args->config.width,
                    "Width multiplier of VGG16's channels (1 = VGG16)")
        ->check(CLI::Range(0.01, 1.0))
        ->capture_default_str();
    sub->add_option("--val-split", args->train.val_split,
                    "Fraction of frames held out for validation")
        ->check(CLI::Range(0.01, 0.9))
        ->capture_default_str();
    sub->add_option("--seed", args->train.seed,
                    "Seed for weights, split, batch order, augmentation")
        ->capture_default_str();
    sub->add_option("--batch-size", args->train.batch_size, "Training batch size")
        ->check(CLI::Range(1, 4096))
        ->capture_default_str();
    sub->add_option("--lr", args->train.learning_rate, "Adam learning rate")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    sub->add_option("--patience", args->train.patience,
                    "Stop after this many epochs without a better validation loss")
        ->check(CLI::Range(1, 10000))
        ->capture_default_str();
    sub->add_option("--lr-patience", args->train.lr_patience,
                    "Halve the learning rate after this many epochs without improvement (0: never)")
        ->check(CLI::Range(0, 10000))
        ->capture_default_str();
    sub->add_option("--margin", args->config.crop.margin,
                    "Context around the box per side, fraction of its longer side")
        ->check(CLI::Range(0.0, 2.0))
        ->capture_default_str();
    sub->add_option("--dropout", args->config.dropout,
                    "Dropout before the hidden FC layers (0: off)")
        ->check(CLI::Range(0.0, 0.9))
        ->capture_default_str();
    sub->add_flag("--no-batch-norm", args->no_batch_norm, "No BatchNorm after the convolutions");
    sub->add_flag("--camera-frame", args->camera_frame,
                  "Learn camera-frame labels directly instead of the crop ray's frame");
    sub->add_flag("--mirror", args->mirror,
                  "Train on crops mirrored left-right at random and predict the mean for the crop "
                  "and its mirror (also turns it on for an --init model)");
    sub->add_flag("--augment", args->train.augmentation.enabled,
                  "Brightness, tint, noise and crop jitter on training crops");
    sub->add_option("--crop-jitter", args->train.augmentation.jitter,
                    "With --augment: crops shifted by up to this fraction of their side and "
                    "scaled by 1 +- it, as a detector's boxes are off")
        ->check(CLI::Range(0.0, 0.3))
        ->capture_default_str();
    sub->add_option("--depth-reference", args->depth_reference,
                    "Zero of the depth channel: over the fruit's ground-truth mask (mask), or the "
                    "median depth in the box's central half, as predict has it (box)")
        ->check(CLI::IsMember({"box", "mask"}))
        ->capture_default_str();
    sub->add_option("--min-visib", args->filter.min_visib_fract,
                    "Skip fruit less visible than this (visib_fract)")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    sub->add_option("--min-area", args->filter.min_area_px, "Skip fruit with fewer visible pixels")
        ->check(CLI::Range(int64_t{1}, int64_t{1} << 30))
        ->capture_default_str();
    sub->add_option(
           "--threads", args->threads,
           "Torch threads (2 is ~1.3x faster on an idle machine, far slower on a busy one)")
        ->check(CLI::Range(1, 64))
        ->capture_default_str();
    sub->add_option("--init", args->init,
                    "Begin from this model's weights, not fresh ones: train a finished model "
                    "further or fine-tune a shipped one on your data (its network options apply)")
        ->check(CLI::ExistingFile);
    sub->add_flag("--resume", args->train.resume,
                  "Continue the training stopped at MODEL.pt.checkpoint (same dataset, options)");
    sub->add_flag("--force", args->force, "Start over, replacing a stopped training's checkpoint");
    sub->add_flag("-q,--quiet", args->quiet, "No progress lines");
    return {
        sub, [args, sub] {
            Args& a = *args;
            if (a.config.crop.input_size_px % 32 != 0) {
                throw CLI::ValidationError("--input-size",
                                           "must be a multiple of 32 (five 2x2 poolings)");
            }
            if (a.train.resume && a.force) {
                throw CLI::ValidationError("--resume", "and --force exclude each other");
            }
            // Written after every epoch, removed once the model is written: a stopped training
            // leaves it, and --resume continues from it.
            a.train.checkpoint = a.model + ".checkpoint";
            if (std::filesystem::exists(a.train.checkpoint) && !a.train.resume && !a.force) {
                ThrowBadInput(a.train.checkpoint.string() +
                              ": a stopped training's checkpoint; --resume continues it, --force "
                              "starts over");
            }
            estimator::ConfigureRuntime(a.threads);
            a.config.modality = estimator::ParseModality(a.modality);
            a.config.batch_norm = !a.no_batch_norm;
            a.config.ray_frame = !a.camera_frame;
            std::optional<estimator::OrientationModel> init;
            if (!a.init.empty()) {
                init = estimator::OrientationModel::Load(a.init);
                TakeNetworkOf(init->config(), a.init, *sub, a.config);
                a.modality = estimator::ModalityName(a.config.modality);
            }
            estimator::LoadStats stats;
            estimator::BoxOptions boxes;  // the annotations' boxes
            boxes.depth_reference = estimator::ParseDepthReference(a.depth_reference);
            estimator::SampleSet set;
            std::string datasets;
            for (const std::string& dataset : a.datasets) {
                estimator::LoadStats one;
                estimator::AppendSampleSet(
                    set, estimator::LoadSampleSet(dataset, a.config, a.filter, boxes,
                                                  DefaultThreads(), &one));
                // Even with -q: a model trained on part of a run should not pass unnoticed.
                if (one.unfinished) {
                    std::fprintf(stderr, "%s\n",
                                 exporters::UnfinishedRunNote(dataset, *one.unfinished).c_str());
                }
                stats.AddCounts(one);
                datasets += (datasets.empty() ? "" : " ") + dataset;
            }
            if (!a.quiet) {
                std::fprintf(
                    stderr,
                    "berrysynth: %lld frames, %lld fruit, %lld crops (%lld less visible than %.2f, "
                    "%lld under %lld px) in %.1f s\n",
                    static_cast<long long>(stats.frames), static_cast<long long>(stats.fruit),
                    static_cast<long long>(stats.kept),
                    static_cast<long long>(stats.dropped_visibility), a.filter.min_visib_fract,
                    static_cast<long long>(stats.dropped_area),
                    static_cast<long long>(a.filter.min_area_px), stats.seconds);
            }
            estimator::OrientationModel model =
                init ? std::move(*init) : estimator::OrientationModel(a.config, a.train.seed);
            model.info().seed = a.train.seed;
            model.info().init = a.init;
            model.info().filter = a.filter;
            model.info().dataset = datasets;
            if (a.mirror) model.info().config.mirror = true;
            if (!a.quiet) {
                std::fprintf(stderr,
                             "berrysynth: %s, %d px, width %g, %lld parameters, %d thread(s)\n",
                             a.modality.c_str(), a.config.crop.input_size_px, a.config.width,
                             static_cast<long long>(model.ParameterCount()), a.threads);
            }
            if (a.train.resume && !a.quiet && !std::filesystem::exists(a.train.checkpoint)) {
                std::fprintf(stderr, "berrysynth: no checkpoint at %s; starting at epoch 1\n",
                             a.train.checkpoint.c_str());
            }
            const std::filesystem::path out(a.model);
            if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
            const auto report = [&](const estimator::EpochReport& r) {
                if (a.quiet) return;
                std::fprintf(
                    stderr,
                    "epoch %3d/%d  train loss %.4f  val loss %.4f  val mean %5.1f deg  lr %.2g  "
                    "%4.0f samples/s  %5.1f s%s\n",
                    r.epoch, r.max_epochs, r.train_loss, r.val_loss, r.val_mean_deg,
                    r.learning_rate, r.train_samples_per_s, r.seconds, r.best ? "  *" : "");
            };
            const int resumed = estimator::Train(model, set, a.train, report);
            model.Save(out);
            std::filesystem::remove(a.train.checkpoint);
            if (!a.quiet) {
                const estimator::ModelInfo& info = model.info();
                std::fprintf(
                    stderr,
                    "berrysynth: best epoch %d of %d (val mean %.1f deg), %lld train / %lld val "
                    "crops, %.0f s%s; model written to %s\n",
                    info.best_epoch, info.epochs_run, info.best_val_mean_deg,
                    static_cast<long long>(info.train_samples),
                    static_cast<long long>(info.val_samples), info.train_seconds,
                    resumed > 0 ? (", resumed after epoch " + std::to_string(resumed)).c_str() : "",
                    a.model.c_str());
            }
            return 0;
        }};
}

}  // namespace berrysynth::tools
