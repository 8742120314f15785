// berrysynth's command line: parse, run one subcommand, map errors to exit codes.
// Exit codes (DESIGN.md): 0 ok, 1 usage, 2 bad input, 3 I/O or backend failure, 4 the dataset
// check found problems. This is the only place that catches.
#include <iostream>
#include <thread>
#include <vector>

#include "scene/error.h"
#include "tools/commands.h"

namespace berrysynth::tools {

int DefaultThreads() {
    return static_cast<int>(std::max(1u, std::min(std::thread::hardware_concurrency(), 8u)));
}

}  // namespace berrysynth::tools

int main(int argc, char** argv) {
    using namespace berrysynth;
    CLI::App app{"berrysynth: synthetic RGB-D strawberry datasets with stem-to-tip orientation labels"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("berrysynth ") + BERRYSYNTH_VERSION);
    const std::vector<tools::Command> commands = {
        tools::AddRenderCommand(app),
        tools::AddValidateCommand(app),
        tools::AddTrainCommand(app),
        tools::AddEvalCommand(app),
        tools::AddPredictCommand(app),
        tools::AddMakeBerryCommand(app),
        tools::AddMergeCommand(app),
        tools::AddStatsCommand(app),
        tools::AddPreviewCommand(app),
        tools::AddReportCommand(app),
        tools::AddSweepCommand(app),
        tools::AddBenchCommand(app),
    };
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 1;
    }
    try {
        for (const tools::Command& c : commands) {
            if (c.subcommand->parsed()) return c.run();
        }
    } catch (const CLI::Error& e) {
        std::cerr << "berrysynth: " << e.what() << "\n";
        return 1;
    } catch (const Error& e) {
        std::cerr << e.what() << "\n";
        return e.kind() == Error::Kind::kBadInput ? 2 : 3;
    } catch (const std::exception& e) {
        std::cerr << "berrysynth: " << e.what() << "\n";
        return 3;
    }
    return 1;
}
