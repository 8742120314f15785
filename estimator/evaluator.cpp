#include "estimator/evaluator.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>

#include "estimator/figures.h"
#include "scene/error.h"
#include "scene/orientation.h"

namespace berrysynth::estimator {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

void WriteText(const fs::path& path, const std::string& text) {
    const fs::path tmp = path.string() + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary);
        out << text;
        if (!out.good()) ThrowIo(path.string() + ": cannot write");
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) ThrowIo(path.string() + ": cannot write: " + ec.message());
}

// A batch of `count` crops cycling through the set's crops.
std::vector<float> Tile(const SampleSet& set, size_t count) {
    const size_t floats = set.FloatsPerSample();
    std::vector<float> out(count * floats);
    for (size_t i = 0; i < count; ++i) {
        std::copy_n(set.Pixels(i % set.samples.size()), floats, out.data() + i * floats);
    }
    return out;
}

}  // namespace

SpeedReport MeasureSpeed(const OrientationModel& model, const SampleSet& set, int threads_batch64) {
    BERRYSYNTH_CHECK(!set.samples.empty());
    SpeedReport r;
    const size_t floats = set.FloatsPerSample();

    r.threads_batch1 = 1;
    SetTorchThreads(1);
    const size_t singles = std::min<size_t>(set.samples.size(), 64);
    for (size_t i = 0; i < 10; ++i) model.PredictNetworkFrame(set.Pixels(i % singles), 1, 1);
    std::vector<double> ms;
    const Clock::time_point budget = Clock::now();
    for (size_t k = 0;
         k < 300 && (k < 30 || std::chrono::duration<double>(Clock::now() - budget).count() < 3);
         ++k) {
        const Clock::time_point t = Clock::now();
        model.PredictNetworkFrame(set.Pixels(k % singles), 1, 1);
        ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t).count());
    }
    std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
    r.ms_per_sample_batch1 = ms[ms.size() / 2];

    r.threads_batch64 = threads_batch64;
    SetTorchThreads(threads_batch64);
    const std::vector<float> batch = Tile(set, 64);
    for (int i = 0; i < 2; ++i) model.PredictNetworkFrame(batch.data(), 64, 64);
    // The best of several rounds: on a shared machine the median still carries other work.
    double best_s = 1e300;
    for (int round = 0; round < 5; ++round) {
        const Clock::time_point t = Clock::now();
        for (int i = 0; i < 4; ++i) model.PredictNetworkFrame(batch.data(), 64, 64);
        best_s = std::min(best_s, std::chrono::duration<double>(Clock::now() - t).count() / 4);
    }
    r.samples_per_s_batch64 = 64 / best_s;
    (void)floats;
    return r;
}

namespace {

// The angular error of each sample's prediction.
std::vector<double> ErrorsDeg(const SampleSet& set,
                              const std::vector<Eigen::Vector3d>& predicted) {
    std::vector<double> out;
    for (size_t i = 0; i < set.samples.size(); ++i)
        out.push_back(AngularErrorDeg(predicted[i], set.samples[i].stem_to_tip));
    return out;
}

}  // namespace

Evaluation Evaluate(const OrientationModel& model, const SampleSet& set, int threads) {
    Evaluation e;
    SetTorchThreads(threads);
    e.predicted = model.Predict(set);
    e.errors_deg = ErrorsDeg(set, e.predicted);
    e.summary = Summarise(e.errors_deg);
    const Coverage& coverage = model.info().coverage;
    std::vector<double> uncovered, covered;
    std::array<std::vector<double>, kVisibilityEdges.size() - 1> by_visibility;
    for (size_t i = 0; i < set.samples.size(); ++i) {
        const Sample& s = set.samples[i];
        const bool seen = coverage.Count(scene::AzimuthBin(s.azimuth_deg), scene::ElevationBin(s.elevation_deg)) > 0;
        (seen ? covered : uncovered).push_back(e.errors_deg[i]);
        size_t bin = 0;
        while (bin + 2 < kVisibilityEdges.size() && s.visib_fract >= kVisibilityEdges[bin + 1]) ++bin;
        by_visibility[bin].push_back(e.errors_deg[i]);
    }
    e.uncovered = Summarise(uncovered);
    e.covered = Summarise(covered);
    for (size_t b = 0; b < by_visibility.size(); ++b) e.by_visibility[b] = Summarise(by_visibility[b]);
    if (!set.samples.empty()) e.speed = MeasureSpeed(model, set, threads);
    return e;
}

std::vector<JitteredError> EvaluateJittered(const OrientationModel& model,
                                            const fs::path& dataset_dir, const BoxOptions& boxes,
                                            const std::vector<double>& fractions,
                                            int load_threads) {
    std::vector<JitteredError> out;
    for (double fraction : fractions) {
        BoxOptions jittered = boxes;
        jittered.jitter = fraction;
        const SampleSet set = LoadSampleSet(dataset_dir, model.config(), model.info().filter,
                                            jittered, load_threads);
        const std::vector<double> errors = ErrorsDeg(set, model.Predict(set));
        out.push_back({fraction, boxes.jitter_seed, Summarise(errors)});
    }
    return out;
}

void WriteEvaluation(const fs::path& dir, const OrientationModel& model, const SampleSet& set,
                     const Evaluation& evaluation, const fs::path& dataset_dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) ThrowIo(dir.string() + ": cannot create the output folder: " + ec.message());

    json predictions = json::array();
    for (size_t i = 0; i < set.samples.size(); ++i) {
        const Eigen::Vector3d& p = evaluation.predicted[i];
        predictions.push_back({{"image_id", set.samples[i].image_id},
                               {"annotation_id", set.samples[i].annotation_id},
                               {"stem_to_tip", {p.x(), p.y(), p.z()}},
                               {"error_deg", evaluation.errors_deg[i]}});
    }
    WriteText(dir / "predictions.json", predictions.dump(1) + "\n");

    const ModelInfo& info = model.info();
    const ErrorSummary& s = evaluation.summary;
    const auto part = [](const ErrorSummary& p) {
        return p.n == 0 ? json{{"n", 0}} : json{{"n", p.n}, {"mean_deg", p.mean_deg}, {"median_deg", p.median_deg}};
    };
    json by_visibility = json::array();
    for (size_t b = 0; b < evaluation.by_visibility.size(); ++b) {
        json bin = part(evaluation.by_visibility[b]);
        bin["visib_fract"] = {kVisibilityEdges[b], kVisibilityEdges[b + 1]};
        by_visibility.push_back(bin);
    }
    json jittered = json::array();
    for (const JitteredError& j : evaluation.jittered) {
        json level = part(j.summary);
        if (j.summary.n > 0) {
            level["p90_deg"] = j.summary.p90_deg;
            level["acc_10deg"] = j.summary.acc_10deg;
            level["acc_20deg"] = j.summary.acc_20deg;
        }
        level["jitter"] = j.jitter;
        level["seed"] = j.seed;
        jittered.push_back(level);
    }
    const LoadStats& load = evaluation.load;
    const json metrics = {
        {"n", s.n},
        {"mean_deg", s.mean_deg},
        {"median_deg", s.median_deg},
        {"p90_deg", s.p90_deg},
        {"acc_10deg", s.acc_10deg},
        {"acc_20deg", s.acc_20deg},
        {"uncovered", part(evaluation.uncovered)},
        {"covered", part(evaluation.covered)},
        {"by_visib_fract", by_visibility},
        {"depth_reference", DepthReferenceName(evaluation.depth_reference)},
        {"box_jitter", jittered},
        {"fruit", load.fruit},
        {"dropped_visib_fract", load.dropped_visibility},
        {"dropped_area", load.dropped_area},
        {"ms_per_sample_batch1", evaluation.speed.ms_per_sample_batch1},
        {"samples_per_s_batch64", evaluation.speed.samples_per_s_batch64},
        {"threads_batch1", evaluation.speed.threads_batch1},
        {"threads_batch64", evaluation.speed.threads_batch64},
        {"modality", ModalityName(info.config.modality)},
        {"input_size", info.config.crop.input_size_px},
        {"width", info.config.width},
        {"batch_norm", info.config.batch_norm},
        {"ray_frame", info.config.ray_frame},
        {"margin", info.config.crop.margin},
        {"parameters", model.ParameterCount()},
        {"min_visib_fract", info.filter.min_visib_fract},
        {"min_area_px", info.filter.min_area_px},
        {"dataset", dataset_dir.string()},
        {"train_dataset", info.dataset},
        {"train_samples", info.train_samples},
        {"val_samples", info.val_samples},
        {"epochs_run", info.epochs_run},
        {"best_epoch", info.best_epoch},
        {"best_val_mean_deg", info.best_val_mean_deg},
        {"train_seconds", info.train_seconds},
    };
    WriteText(dir / "metrics.json", metrics.dump(2) + "\n");

    const std::string name = ModalityName(info.config.modality);
    fs::path dataset_name = dataset_dir.lexically_normal();
    if (dataset_name.filename().empty()) dataset_name = dataset_name.parent_path();
    WritePng((dir / "error_histogram.png").string(),
             ErrorHistogram(evaluation.errors_deg,
                            "angular error, " + name + ", " + dataset_name.filename().string()));
    WritePng((dir / "error_map.png").string(),
             ErrorMap(set.samples, evaluation.errors_deg, info.coverage,
                      "test error over the training coverage (" + name + ")"));
    if (!set.samples.empty()) {
        WritePng((dir / "best_worst.png").string(),
                 BestWorstSheet(set, evaluation.predicted, evaluation.errors_deg, 8));
    }
}

}  // namespace berrysynth::estimator
