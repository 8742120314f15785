// berrysynth eval MODEL.pt DATASET -o DIR: errors, speed and the paper's figures on a dataset.
#include <cstdio>
#include <memory>
#include <vector>

#include "estimator/evaluator.h"
#include "estimator/orientation_model.h"
#include "estimator/sample_set.h"
#include "exporters/coco_json.h"
#include "tools/commands.h"

namespace berrysynth::tools {

Command AddEvalCommand(CLI::App& app) {
    struct Args {
        std::string model, dataset, out, depth_reference = "box";
        std::vector<double> jitters = {0.05, 0.10};
        uint64_t jitter_seed = 1;
        int threads = 1;  // see train_command.cpp
        bool quiet = false;
    };
    auto args = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand(kEstimatorCommands[1].first, kEstimatorCommands[1].second);
    sub->add_option("model", args->model, "Model file from berrysynth train")->required();
    sub->add_option("dataset", args->dataset, "Dataset folder")->required();
    sub->add_option("-o,--out", args->out, "Folder for predictions.json, metrics.json and figures")
        ->required();
    sub->add_option("--threads", args->threads,
                    "Torch threads for batched inference (batch 1 is timed with 1)")
        ->check(CLI::Range(1, 64))
        ->capture_default_str();
    sub->add_option("--depth-reference", args->depth_reference,
                    "Zero of the depth channel: the median depth in the box's central half, as "
                    "predict has it (box), or over the fruit's ground-truth mask (mask: the "
                    "README's paper-protocol table)")
        ->check(CLI::IsMember({"box", "mask"}))
        ->capture_default_str();
    sub->add_option("--box-jitter", args->jitters,
                    "Also evaluate with each box edge moved by up to this fraction of the box's "
                    "size (a detector's boxes), one figure per value")
        ->check(CLI::Range(0.001, 0.45))
        ->capture_default_str();
    sub->add_option("--jitter-seed", args->jitter_seed, "Seed of the box jitter")
        ->capture_default_str();
    sub->add_flag("-q,--quiet", args->quiet, "No summary lines");
    return {
        sub, [args] {
            estimator::ConfigureRuntime(args->threads);
            const estimator::OrientationModel model =
                estimator::OrientationModel::Load(args->model);
            const estimator::ModelInfo& info = model.info();
            estimator::BoxOptions boxes;
            boxes.depth_reference = estimator::ParseDepthReference(args->depth_reference);
            boxes.jitter_seed = args->jitter_seed;
            estimator::LoadStats stats;
            const estimator::SampleSet set = estimator::LoadSampleSet(
                args->dataset, info.config, info.filter, boxes, DefaultThreads(), &stats);
            if (stats.unfinished) {  // even with -q, as in train
                std::fprintf(stderr, "%s\n",
                             exporters::UnfinishedRunNote(args->dataset, *stats.unfinished).c_str());
            }
            estimator::Evaluation e = estimator::Evaluate(model, set, args->threads);
            e.load = stats;
            e.depth_reference = boxes.depth_reference;
            e.jittered = estimator::EvaluateJittered(model, args->dataset, boxes, args->jitters,
                                                     DefaultThreads());
            estimator::WriteEvaluation(args->out, model, set, e, args->dataset);
            if (!args->quiet) {
                const estimator::ErrorSummary& s = e.summary;
                std::printf(
                    "%s: n %zu  mean %.1f  median %.1f  p90 %.1f deg  <10 deg %.0f %%  <20 deg "
                    "%.0f %%  "
                    "batch 1 %.2f ms  batch 64 %.0f berries/s\n",
                    estimator::ModalityName(info.config.modality).c_str(), s.n, s.mean_deg,
                    s.median_deg, s.p90_deg, 100 * s.acc_10deg, 100 * s.acc_20deg,
                    e.speed.ms_per_sample_batch1, e.speed.samples_per_s_batch64);
                std::printf("  orientations without training labels: n %zu  mean %.1f deg;  the others: n %zu  mean %.1f deg\n",
                            e.uncovered.n, e.uncovered.mean_deg, e.covered.n, e.covered.mean_deg);
                std::printf("  depth centred on the %s",
                            args->depth_reference == "box" ? "box's central half (as predict)"
                                                           : "fruit's ground-truth mask");
                const char* sep = ";  boxes jittered by";
                for (const estimator::JitteredError& j : e.jittered) {
                    std::printf("%s %g %%: mean %.1f  median %.1f deg", sep, 100 * j.jitter,
                                j.summary.mean_deg, j.summary.median_deg);
                    sep = ", by";
                }
                std::printf("\n  fruit %lld: dropped %lld less visible than %.2f, %lld under %lld "
                            "px\n",
                            static_cast<long long>(stats.fruit),
                            static_cast<long long>(stats.dropped_visibility),
                            info.filter.min_visib_fract, static_cast<long long>(stats.dropped_area),
                            static_cast<long long>(info.filter.min_area_px));
                std::fprintf(stderr, "berrysynth: evaluation written to %s\n", args->out.c_str());
            }
            return 0;
        }};
}

}  // namespace berrysynth::tools
