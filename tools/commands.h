// Subcommands of the berrysynth executable. Each Add*Command registers one subcommand with its
// options on `app` and returns what to run when the user chose it; the runner returns the exit
// code (DESIGN.md) and lets berrysynth::Error propagate to main, which maps it.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <utility>

namespace berrysynth::tools {

struct Command {
    CLI::App* subcommand = nullptr;
    std::function<int()> run;
};

int DefaultThreads();

// The commands of berrysynth-estimator (main.cpp), with their one-line descriptions.
inline constexpr std::pair<const char*, const char*> kEstimatorCommands[] = {
    {"train", "Train the stem-to-tip orientation estimator on a dataset"},
    {"eval", "Evaluate an orientation model on a dataset"},
    {"predict", "Stem-to-tip vectors for detected berries in one image"},
};

Command AddRenderCommand(CLI::App& app);
Command AddValidateCommand(CLI::App& app);
Command AddTrainCommand(CLI::App& app);
Command AddEvalCommand(CLI::App& app);
Command AddPredictCommand(CLI::App& app);
Command AddMakeBerryCommand(CLI::App& app);
Command AddMakePlantCommand(CLI::App& app);
Command AddInspectCommand(CLI::App& app);
Command AddMergeCommand(CLI::App& app);
Command AddStatsCommand(CLI::App& app);
Command AddPreviewCommand(CLI::App& app);
Command AddReportCommand(CLI::App& app);
Command AddSweepCommand(CLI::App& app);
Command AddBenchCommand(CLI::App& app);
Command AddExportFrameCommand(CLI::App& app);

}  // namespace berrysynth::tools
