#include "tests/tools/cli.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>

#include "tests/test_paths.h"

namespace berrysynth::testing {

CommandResult RunShell(const std::string& command) {
    CommandResult r;
    FILE* pipe = popen((command + " 2>&1").c_str(), "r");
    if (pipe == nullptr) return r;
    std::array<char, 4096> buf;
    size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
    const int status = pclose(pipe);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

CommandResult RunBerrysynth(const std::string& args) {
    return RunShell("cd '" + SourceDir().string() + "' && '" + BerrysynthBinary().string() + "' " + args);
}

std::string Quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

nlohmann::json ReadJson(const std::filesystem::path& path) { return nlohmann::json::parse(Slurp(path)); }

}  // namespace berrysynth::testing
