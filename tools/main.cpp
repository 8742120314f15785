// berrysynth's command line: parse, run one subcommand, map errors to exit codes.
// Exit codes (DESIGN.md): 0 ok, 1 usage, 2 bad input, 3 I/O or backend failure, 4 the dataset
// check found problems. This is the only place that catches.
//
// Built twice: `berrysynth` with every command but the estimator's, and `berrysynth-estimator`
// (BERRYSYNTH_ESTIMATOR) with train, eval and predict. Loading libtorch takes about a second,
// which `validate` or `render` should not pay; berrysynth hands those three commands over to
// berrysynth-estimator, next to it, with exec, so users see one program.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <thread>
#include <vector>

#include "scene/error.h"
#include "tools/commands.h"

namespace berrysynth::tools {

int DefaultThreads() {
    return static_cast<int>(std::max(1u, std::min(std::thread::hardware_concurrency(), 8u)));
}

namespace {

#ifndef BERRYSYNTH_ESTIMATOR
// Replaces this process by berrysynth-estimator with the same arguments; returns only on failure.
int RunEstimator(char** argv) {
    std::error_code error;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
    const std::filesystem::path estimator = self.parent_path() / "berrysynth-estimator";
    execv(estimator.c_str(), argv);
    std::cerr << "berrysynth: cannot run " << estimator.string() << " (" << std::strerror(errno)
              << "); it is built and installed next to berrysynth\n";
    return 3;
}
#endif

}  // namespace
}  // namespace berrysynth::tools

int main(int argc, char** argv) {
    using namespace berrysynth;
    CLI::App app{"berrysynth: synthetic RGB-D strawberry datasets with stem-to-tip orientation labels"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("berrysynth ") + BERRYSYNTH_VERSION);
#ifdef BERRYSYNTH_ESTIMATOR
    const std::vector<tools::Command> commands = {
        tools::AddTrainCommand(app),
        tools::AddEvalCommand(app),
        tools::AddPredictCommand(app),
    };
#else
    for (const auto& [name, description] : tools::kEstimatorCommands) {
        if (argc > 1 && std::string(argv[1]) == name) return tools::RunEstimator(argv);
        // Listed for --help; never parsed, since the arguments go to berrysynth-estimator.
        app.add_subcommand(name, description);
    }
    const std::vector<tools::Command> commands = {
        tools::AddRenderCommand(app),
        tools::AddValidateCommand(app),
        tools::AddMakeBerryCommand(app),
        tools::AddMakePlantCommand(app),
        tools::AddInspectCommand(app),
        tools::AddMergeCommand(app),
        tools::AddStatsCommand(app),
        tools::AddPreviewCommand(app),
        tools::AddReportCommand(app),
        tools::AddSweepCommand(app),
        tools::AddBenchCommand(app),
        tools::AddExportFrameCommand(app),
    };
#endif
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
