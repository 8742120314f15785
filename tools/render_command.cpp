#include <cstdio>
#include <memory>

#include "exporters/render_job.h"
#include "tools/commands.h"

namespace berrysynth::tools {

Command AddRenderCommand(CLI::App& app) {
    struct Args {
        exporters::RenderOptions options;
        bool resume = false, force = false;
    };
    auto args = std::make_shared<Args>();
    args->options.threads = DefaultThreads();
    CLI::App* sub = app.add_subcommand("render", "Render a dataset from a YAML scene spec");
    sub->add_option("spec", args->options.spec, "Scene spec (YAML)")->required();
    sub->add_option("-o,--out", args->options.out, "Output dataset folder")->required();
    sub->add_option("-n,--frames", args->options.frames, "Number of frames (overrides the spec)")
        ->check(CLI::Range(int64_t{1}, int64_t{100'000'000}));
    sub->add_option("--seed", args->options.seed, "Seed (overrides the spec)");
    sub->add_option("--threads", args->options.threads, "Worker threads")->check(CLI::Range(1, 64));
    sub->add_flag("--resume", args->resume, "Continue an interrupted run in the output folder");
    sub->add_flag("--force", args->force, "Replace berrysynth's files in a non-empty output folder");
    sub->add_flag("-q,--quiet", args->options.quiet, "No progress lines");
    return {sub, [args] {
                if (args->resume && args->force) throw CLI::ValidationError("--resume and --force exclude each other");
                exporters::RenderOptions& o = args->options;
                o.mode = args->resume ? exporters::OutputMode::kResume
                                      : args->force ? exporters::OutputMode::kForce : exporters::OutputMode::kNew;
                exporters::RunRender(o);
                if (!o.quiet) std::fprintf(stderr, "berrysynth: dataset written to %s\n", o.out.c_str());
                return 0;
            }};
}

}  // namespace berrysynth::tools
