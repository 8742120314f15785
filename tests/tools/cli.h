// Runs the real berrysynth binary, as a user would, and captures what it prints.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace berrysynth::testing {

struct CommandResult {
    int exit_code = -1;
    std::string output;  // stdout and stderr together
};

// `args` is appended to the binary's path and run through the shell.
CommandResult RunBerrysynth(const std::string& args);
CommandResult RunShell(const std::string& command);
// `path` in single quotes, for a command line.
std::string Quoted(const std::filesystem::path& path);
// The JSON file's contents (a parse error if it cannot be read).
nlohmann::json ReadJson(const std::filesystem::path& path);

}  // namespace berrysynth::testing
