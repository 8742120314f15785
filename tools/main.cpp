// berrysynth's command line: parse, run one subcommand, map errors to exit codes.
// Exit codes (DESIGN.md): 0 ok, 1 usage, 2 bad input, 3 I/O or backend failure, 4 the dataset
// check found problems. This is the only place that catches.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <thread>

#include "exporters/render_job.h"
#include "exporters/validator.h"
#include "scene/error.h"

namespace {

using namespace berrysynth;

int DefaultThreads() { return static_cast<int>(std::max(1u, std::min(std::thread::hardware_concurrency(), 8u))); }

int Validate(const std::string& dir, int threads) {
    const exporters::ValidationReport report = exporters::ValidateDataset(dir, threads);
    for (const exporters::Problem& p : report.problems) std::cout << p.ToString() << "\n";
    std::cout << "validate: " << report.images << " images, " << report.annotations << " annotations, "
              << report.problems.size() << " problems\n";
    return report.problems.empty() ? 0 : 4;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"berrysynth: synthetic RGB-D strawberry datasets with stem-to-tip orientation labels"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("berrysynth ") + BERRYSYNTH_VERSION);

    exporters::RenderOptions render;
    render.threads = DefaultThreads();
    bool resume = false, force = false;
    CLI::App* render_cmd = app.add_subcommand("render", "Render a dataset from a YAML scene spec");
    render_cmd->add_option("spec", render.spec, "Scene spec (YAML)")->required();
    render_cmd->add_option("-o,--out", render.out, "Output dataset folder")->required();
    render_cmd->add_option("-n,--frames", render.frames, "Number of frames (overrides the spec)")->check(CLI::Range(int64_t{1}, int64_t{100'000'000}));
    render_cmd->add_option("--seed", render.seed, "Seed (overrides the spec)");
    render_cmd->add_option("--threads", render.threads, "Worker threads")->check(CLI::Range(1, 64));
    render_cmd->add_flag("--resume", resume, "Continue an interrupted run in the output folder");
    render_cmd->add_flag("--force", force, "Replace berrysynth's files in a non-empty output folder");
    render_cmd->add_flag("-q,--quiet", render.quiet, "No progress lines");

    std::string validate_dir;
    int validate_threads = DefaultThreads();
    CLI::App* validate_cmd = app.add_subcommand("validate", "Check every label of a dataset against its files (exit 4 on problems)");
    validate_cmd->add_option("dataset", validate_dir, "Dataset folder")->required();
    validate_cmd->add_option("--threads", validate_threads, "Worker threads")->check(CLI::Range(1, 64));

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 1;
    }
    try {
        if (render_cmd->parsed()) {
            if (resume && force) throw CLI::ValidationError("--resume and --force exclude each other");
            render.mode = resume ? exporters::OutputMode::kResume
                                 : force ? exporters::OutputMode::kForce : exporters::OutputMode::kNew;
            exporters::RunRender(render);
            if (!render.quiet) std::fprintf(stderr, "berrysynth: dataset written to %s\n", render.out.c_str());
            return 0;
        }
        if (validate_cmd->parsed()) return Validate(validate_dir, validate_threads);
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
