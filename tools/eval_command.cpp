// berrysynth eval MODEL.pt DATASET -o DIR: errors, speed and the paper's figures on a dataset.
#include <cstdio>
#include <memory>

#include "estimator/evaluator.h"
#include "estimator/orientation_model.h"
#include "estimator/sample_set.h"
#include "exporters/coco_json.h"
#include "tools/commands.h"

namespace berrysynth::tools {

Command AddEvalCommand(CLI::App& app) {
    struct Args {
        std::string model, dataset, out;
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
    sub->add_flag("-q,--quiet", args->quiet, "No summary line");
    return {
        sub, [args] {
            estimator::ConfigureRuntime(args->threads);
            const estimator::OrientationModel model =
                estimator::OrientationModel::Load(args->model);
            const estimator::ModelInfo& info = model.info();
            estimator::LoadStats stats;
            const estimator::SampleSet set = estimator::LoadSampleSet(
                args->dataset, info.config, info.filter, DefaultThreads(), &stats);
            if (stats.unfinished) {  // even with -q, as in train
                std::fprintf(stderr, "%s\n",
                             exporters::UnfinishedRunNote(args->dataset, *stats.unfinished).c_str());
            }
            const estimator::Evaluation e = estimator::Evaluate(model, set, args->threads);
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
                std::fprintf(stderr, "berrysynth: evaluation written to %s\n", args->out.c_str());
            }
            return 0;
        }};
}

}  // namespace berrysynth::tools
