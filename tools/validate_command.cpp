#include <iostream>
#include <memory>

#include "exporters/analysis/validator.h"
#include "exporters/coco_json.h"
#include "tools/commands.h"

namespace berrysynth::tools {

Command AddValidateCommand(CLI::App& app) {
    struct Args {
        std::string dir;
        int threads = DefaultThreads();
        bool json = false;
    };
    auto args = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand("validate", "Check every label of a dataset against its files (exit 4 on problems, or when the run is unfinished)");
    sub->add_option("dataset", args->dir, "Dataset folder")->required();
    sub->add_option("--threads", args->threads, "Worker threads")->check(CLI::Range(1, 64));
    sub->add_flag("--json", args->json, "Print one JSON object (images, annotations, problems, ok) instead of lines");
    return {sub, [args] {
                const analysis::ValidationReport report = analysis::ValidateDataset(args->dir, args->threads);
                // A stopped run's frames can be checked, but `validate OUT && use OUT` must not
                // pass a dataset that lacks frames: exit 4 even when they all agree.
                if (report.unfinished) std::cerr << exporters::UnfinishedRunNote(args->dir, *report.unfinished) << "\n";
                if (args->json) {
                    std::cout << analysis::ValidationReportToJson(report) << "\n";
                    return report.ok() ? 0 : 4;
                }
                for (const analysis::Problem& p : report.problems) std::cout << p.ToString() << "\n";
                std::cout << "validate: " << report.images << " images, " << report.annotations << " annotations, "
                          << report.problems.size() << " problems";
                if (report.unfinished) {
                    std::cout << "; unfinished run: " << report.unfinished->finished << " of "
                              << report.unfinished->frame_count << " frames";
                }
                std::cout << "\n";
                return report.ok() ? 0 : 4;
            }};
}

}  // namespace berrysynth::tools
