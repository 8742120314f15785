#include <iostream>
#include <memory>

#include "exporters/analysis/preview.h"
#include "exporters/coco_json.h"
#include "exporters/dataset_writer.h"
#include "exporters/png_encoder.h"
#include "scene/error.h"
#include "tools/commands.h"

namespace berrysynth::tools {

Command AddPreviewCommand(CLI::App& app) {
    struct Args {
        std::string dir;
        std::string out;
        std::vector<int64_t> frames;
        int count = 6;
        int panel_width = analysis::kDefaultPreviewPanelWidth;
    };
    auto args = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand("preview",
                                       "Contact sheet of frames: RGB with stem-to-tip arrows, "
                                       "boxes and mask outlines, depth, instances");
    sub->add_option("dataset", args->dir, "Dataset folder")->required();
    sub->add_option("-o,--output", args->out, "The PNG to write")->required();
    CLI::Option* frames =
        sub->add_option("--frames", args->frames, "Frame indices to show, e.g. 0,3,7")
            ->delimiter(',')
            ->check(CLI::NonNegativeNumber);
    sub->add_option("--count", args->count,
                    "Number of frames, spread evenly over the dataset (default 6)")
        ->check(CLI::Range(1, 1000))
        ->excludes(frames);
    sub->add_option("--panel-width", args->panel_width,
                    "Width of each of the three panels in pixels")
        ->check(CLI::Range(64, 4096));
    return {sub, [args] {
                const exporters::Dataset dataset = exporters::ReadDataset(args->dir);
                if (dataset.unfinished) std::cerr << exporters::UnfinishedRunNote(args->dir, *dataset.unfinished) << "\n";
                const std::vector<int64_t> frames =
                    args->frames.empty() ? analysis::SpreadFrames(dataset, args->count)
                                         : args->frames;
                if (frames.empty())
                    ThrowBadInput(args->dir + ": the dataset has no frames to preview");
                const cv::Mat sheet =
                    analysis::RenderContactSheet(args->dir, dataset, frames, args->panel_width);
                const std::filesystem::path out(args->out);
                std::error_code ec;
                if (out.has_parent_path())
                    std::filesystem::create_directories(out.parent_path(), ec);
                if (ec) {
                    ThrowBadInput(out.parent_path().string() +
                                  ": cannot create the folder for the preview: " + ec.message());
                }
                exporters::WriteFileAtomically(out, exporters::EncodePng(sheet));
                std::cout << "preview: " << frames.size() << " frames, " << sheet.cols << "x"
                          << sheet.rows << " px, wrote " << out.string() << "\n";
                return 0;
            }};
}

}  // namespace berrysynth::tools
