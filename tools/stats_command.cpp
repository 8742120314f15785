#include <iostream>
#include <memory>

#include "exporters/analysis/stats.h"
#include "exporters/coco_json.h"
#include "tools/commands.h"

namespace berrysynth::tools {

Command AddStatsCommand(CLI::App& app) {
    struct Args {
        std::string dir;
        std::string out;
    };
    auto args = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand("stats",
                                       "Count, histogram and plot a dataset's labels: stats.json "
                                       "and PNG plots, orientation coverage included");
    sub->add_option("dataset", args->dir, "Dataset folder")->required();
    sub->add_option("-o,--output", args->out, "Folder for stats.json and the plots (created)")
        ->required();
    return {sub, [args] {
                const exporters::Dataset dataset = exporters::ReadDataset(args->dir);
                if (dataset.unfinished) std::cerr << exporters::UnfinishedRunNote(args->dir, *dataset.unfinished) << "\n";
                const analysis::DatasetStats stats = analysis::ComputeStats(dataset);
                const auto written = analysis::WriteStats(stats, args->out);
                std::cout << "stats: " << stats.images << " images, " << stats.annotations
                          << " annotations, " << stats.fruit
                          << " fruit; orientation bins occupied: " << stats.coverage.OccupiedBins()
                          << " of "
                          << analysis::CoverageMap::kAzimuthBins *
                                 analysis::CoverageMap::kElevationBins
                          << "\n";
                for (const auto& path : written) std::cout << "  wrote " << path.string() << "\n";
                return 0;
            }};
}

}  // namespace berrysynth::tools
