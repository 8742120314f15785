// berrysynth sweep through the real CLI: every point rendered with its overrides, sweep.json,
// bad override paths, and kill -9 mid-sweep then --resume == an uninterrupted sweep.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "scene/spec/scene_spec.h"
#include "tests/test_paths.h"
#include "tests/tools/cli.h"

namespace berrysynth::testing {
namespace {

namespace fs = std::filesystem;

size_t CountRecords(const fs::path& dataset) {
    std::error_code ec;
    size_t n = 0;
    for (fs::directory_iterator it(dataset / ".berrysynth" / "frames", ec), end; !ec && it != end; it.increment(ec)) {
        n += it->path().extension() == ".json";
    }
    return n;
}

constexpr const char* kPoints[] = {"lights.0.intensity=2,fruit.0.count=0", "lights.0.intensity=2,fruit.0.count=1",
                                   "lights.0.intensity=3,fruit.0.count=0", "lights.0.intensity=3,fruit.0.count=1"};

class SweepCliTest : public ::testing::Test {
protected:
    // The dataset date comes from SOURCE_DATE_EPOCH, so that two sweeps compare byte for byte.
    void SetUp() override {
        ::setenv("SOURCE_DATE_EPOCH", "0", 1);
        scratch_ = ScratchDir();
        sweep_ = scratch_ / "sweep.yaml";
        std::ofstream(sweep_) << "base: " << (SourceDir() / "scenes" / "demo.yaml").string() << "\n"
                              << "grid:\n"
                              << "  lights.0.intensity: [2, 3]\n"
                              << "  fruit.0.count: [0, 1]\n";
    }
    void TearDown() override { ::unsetenv("SOURCE_DATE_EPOCH"); }

    std::string SweepArgs(const fs::path& out) const {
        return "sweep '" + sweep_.string() + "' -o '" + out.string() + "' -n 3 --threads 2 -q";
    }

    fs::path scratch_, sweep_;
};

TEST_F(SweepCliTest, RendersEveryPointWithItsOverridesAndIndexesThem) {
    const fs::path out = scratch_ / "out";
    const CommandResult r = RunBerrysynth(SweepArgs(out));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(r.output, "") << "-q prints nothing";

    const auto index = nlohmann::json::parse(Slurp(out / "sweep.json"));
    EXPECT_EQ(index["sweep"], sweep_.string());
    EXPECT_EQ(index["base"], (SourceDir() / "scenes" / "demo.yaml").string());
    ASSERT_EQ(index["points"].size(), 4u) << index.dump(1);
    const double intensity[] = {2, 2, 3, 3}, count[] = {0, 1, 0, 1};
    for (size_t k = 0; k < 4; ++k) {
        SCOPED_TRACE(kPoints[k]);
        const auto& point = index["points"][k];
        EXPECT_EQ(point["name"], kPoints[k]);
        EXPECT_EQ(point["dataset"], kPoints[k]);
        EXPECT_EQ(point["overrides"], nlohmann::json::parse(R"({"lights.0.intensity": )" + std::to_string(int(intensity[k])) +
                                                            R"(, "fruit.0.count": )" + std::to_string(int(count[k])) + "}"));
        EXPECT_EQ(point["frames"], 3);
        const fs::path dataset = out / kPoints[k];
        const CommandResult v = RunBerrysynth("validate '" + dataset.string() + "'");
        EXPECT_EQ(v.exit_code, 0) << v.output;
        const auto annotations = nlohmann::json::parse(Slurp(dataset / "annotations.json"));
        EXPECT_EQ(annotations["images"].size(), 3u);
        EXPECT_EQ(point["spec_sha256"], annotations["info"]["scene_spec_sha256"]);
        // The point's scene.yaml is a complete spec holding its overrides; named as if it stood
        // beside demo.yaml so that the relative mesh paths resolve.
        const scene::SceneSpec spec = scene::ParseSceneSpec(Slurp(dataset / "scene.yaml"), SourceDir() / "scenes" / "point.yaml");
        EXPECT_EQ(spec.lights.at(0).intensity.kind, scene::Scalar::Kind::kConstant);
        EXPECT_EQ(spec.lights.at(0).intensity.a, intensity[k]);
        EXPECT_EQ(spec.fruit.at(0).count.a, count[k]);
        EXPECT_EQ(spec.fruit.size(), 6u);
        EXPECT_EQ(spec.frames, 3);
    }
    EXPECT_NE(Slurp(out / kPoints[0] / "annotations.json"), Slurp(out / kPoints[1] / "annotations.json"));

    // Resuming a finished sweep renders nothing and changes nothing.
    const fs::path copy = scratch_ / "copy";
    fs::copy(out, copy, fs::copy_options::recursive);
    const CommandResult again = RunBerrysynth(SweepArgs(out) + " --resume");
    ASSERT_EQ(again.exit_code, 0) << again.output;
    EXPECT_EQ(TreeDifference(copy, out), "");
    const CommandResult loud = RunBerrysynth("sweep '" + sweep_.string() + "' -o '" + out.string() + "' -n 3 --resume");
    ASSERT_EQ(loud.exit_code, 0) << loud.output;
    EXPECT_NE(loud.output.find("berrysynth: 0 frames rendered in "), std::string::npos) << loud.output;
    EXPECT_NE(loud.output.find(", 12 done before\n"), std::string::npos) << loud.output;

    const CommandResult refused = RunBerrysynth(SweepArgs(out));
    EXPECT_EQ(refused.exit_code, 2) << refused.output;
    EXPECT_EQ(refused.output, out.string() + ": the output folder already holds files; pass --resume to continue an interrupted sweep, --force to replace berrysynth's files, or choose another folder\n");
}

TEST_F(SweepCliTest, BadOverridePathsExitTwoWithTheSweepFileLocationAndWriteNothing) {
    const std::string base = "base: " + (SourceDir() / "scenes" / "demo.yaml").string() + "\n";
    const std::pair<std::string, std::string> cases[] = {
        {"grid:\n  lights.0.intensity: [2]\n  lights.0.intensty: [1, 2]\n",
         ":4:3: unknown key 'intensty' in lights[] (did you mean 'intensity'?)"},
        {"points:\n  - {fruit.0.count: 1}\n  - {lights.7.intensity: 2}\n",
         ":4:6: override 'lights.7.intensity': lights is a list of 2; '7' is not one of its indices (0 to 1)"},
        {"points:\n  - {sensr.depth_noise: realsense}\n", ":3:6: unknown key 'sensr' in the spec (did you mean 'sensor'?)"},
        {"grid:\n  seed.x: [1]\n", ":3:3: override 'seed.x': seed is a single value, so 'x' cannot be under it"},
        {"grid:\n  lights..intensity: [1]\n",
         ":3:3: override 'lights..intensity': empty key in the path; write keys joined by single dots, like lights.0.intensity"},
        {"grid:\n  lights.0.intensity: [-1]\n", ":3:3: lights[].intensity must lie in [0, 1e+06], not -1"},
        {"grid:\n  fruit.0.count: [1, 1]\n",
         ":3:3: points 0 and 1 would both be written to 'fruit.0.count=1'; make their values differ"},
        {"gird:\n  fruit.0.count: [1]\n", ":2:1: unknown key 'gird' in the sweep (did you mean 'grid'?)"},
    };
    for (const auto& [body, message] : cases) {
        SCOPED_TRACE(body);
        std::ofstream(sweep_) << base << body;
        const fs::path out = scratch_ / "out";
        const CommandResult r = RunBerrysynth(SweepArgs(out));
        EXPECT_EQ(r.exit_code, 2) << r.output;
        EXPECT_EQ(r.output, sweep_.string() + message + "\n");
        EXPECT_FALSE(fs::exists(out));
    }
}

// A berrysynth process of our own, so that it can be killed at a chosen moment.
pid_t Start(const std::vector<std::string>& args, const fs::path& log) {
    std::vector<std::string> all = {BerrysynthBinary().string()};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t pid = fork();
    if (pid == 0) {
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd < 0) _exit(126);
        ::dup2(fd, 1);
        ::dup2(fd, 2);
        ::execv(argv[0], argv.data());
        _exit(127);
    }
    return pid;
}

TEST_F(SweepCliTest, KillNineMidSweepThenResumeEqualsAnUninterruptedSweep) {
    const fs::path reference = scratch_ / "reference";
    const CommandResult whole = RunBerrysynth(SweepArgs(reference));
    ASSERT_EQ(whole.exit_code, 0) << whole.output;

    // Killed inside the first point, and inside the third with two points finished.
    const std::pair<int, size_t> kill_at[] = {{0, 1}, {2, 1}};
    for (const auto& [point, records] : kill_at) {
        const fs::path out = scratch_ / ("killed_" + std::to_string(point));
        SCOPED_TRACE(out.string());
        const pid_t pid = Start({"sweep", sweep_.string(), "-o", out.string(), "-n", "3", "--threads", "2", "-q"},
                                scratch_ / "killed.log");
        int status = 0;
        bool exited = false;
        while (!(exited = ::waitpid(pid, &status, WNOHANG) == pid) && CountRecords(out / kPoints[point]) < records) {
            std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
        ASSERT_FALSE(exited) << "the sweep ended before it could be killed: " << Slurp(scratch_ / "killed.log");
        ::kill(pid, SIGKILL);
        ::waitpid(pid, &status, 0);
        EXPECT_FALSE(fs::exists(out / "sweep.json")) << "a killed sweep must not look complete";
        EXPECT_FALSE(fs::exists(out / kPoints[point] / "annotations.json"));

        const CommandResult resumed = RunBerrysynth(SweepArgs(out) + " --resume");
        ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
        EXPECT_EQ(TreeDifference(reference, out), "") << "the resumed sweep differs from an uninterrupted one";
    }
}

TEST(RenderProgressTest, PlainLinesWhenNotATerminalAndNothingWithQuiet) {
    const fs::path out = ScratchDir();
    const CommandResult loud = RunBerrysynth("render scenes/demo.yaml -o '" + (out / "a").string() + "' -n 2 --threads 2");
    ASSERT_EQ(loud.exit_code, 0) << loud.output;
    EXPECT_EQ(loud.output.find('\r'), std::string::npos) << "no bar drawing into a pipe: " << loud.output;
    EXPECT_EQ(loud.output.rfind("berrysynth: 2 frames rendered in ", 0), 0u) << loud.output;
    const CommandResult quiet = RunBerrysynth("render scenes/demo.yaml -o '" + (out / "b").string() + "' -n 2 --threads 2 -q");
    ASSERT_EQ(quiet.exit_code, 0) << quiet.output;
    EXPECT_EQ(quiet.output, "");
}

}  // namespace
}  // namespace berrysynth::testing
