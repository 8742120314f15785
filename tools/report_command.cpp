#include <iostream>
#include <memory>

#include "exporters/analysis/report.h"
#include "exporters/coco_json.h"
#include "tools/commands.h"

namespace berrysynth::tools {

Command AddReportCommand(CLI::App& app) {
    struct Args {
        std::string dir;
        std::string out;
        analysis::ReportOptions options;
    };
    auto args = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand(
        "report",
        "One self-contained HTML page with a dataset's statistics, plots and a preview gallery");
    sub->add_option("dataset", args->dir, "Dataset folder")->required();
    sub->add_option("-o,--output", args->out, "The HTML file to write")->required();
    sub->add_option("--count", args->options.gallery_frames,
                    "Frames in the preview gallery (default 6)")
        ->check(CLI::Range(0, 200));
    sub->add_option("--panel-width", args->options.panel_width,
                    "Width of each preview panel in pixels")
        ->check(CLI::Range(64, 4096));
    return {sub, [args] {
                if (const auto unfinished = analysis::WriteReport(args->dir, args->out, args->options)) {
                    std::cerr << exporters::UnfinishedRunNote(args->dir, *unfinished) << "\n";
                }
                std::cout << "report: wrote " << args->out << "\n";
                return 0;
            }};
}

}  // namespace berrysynth::tools
