// The faults a long render meets on a shared cluster (issue 8, DESIGN.md "Errors" 6): kill -9 at
// any moment, an output folder that cannot be written or vanishes, a full disk. Each ends in a
// clear exit 3 (or death) and leaves either nothing or a state that --resume completes into
// exactly the dataset an uninterrupted run writes.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "tests/test_paths.h"
#include "tests/tools/cli.h"

namespace berrysynth::testing {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kSpec = "scenes/demo.yaml";

std::string Quoted(const fs::path& p) { return "'" + p.string() + "'"; }

size_t CountRecords(const fs::path& out) {
    std::error_code ec;
    size_t n = 0;
    for (fs::directory_iterator it(out / ".berrysynth" / "frames", ec), end; !ec && it != end;
         it.increment(ec)) {
        if (it->path().extension() == ".json") ++n;
    }
    return n;
}

std::vector<std::string> RecordStems(const fs::path& out) {
    std::vector<std::string> stems;
    for (const auto& entry : fs::directory_iterator(out / ".berrysynth" / "frames")) {
        if (entry.path().extension() == ".json") stems.push_back(entry.path().stem().string());
    }
    return stems;
}

std::vector<std::string> TmpFiles(const fs::path& dir) {
    std::vector<std::string> found;
    for (const auto& entry : fs::recursive_directory_iterator(dir)) {
        if (entry.path().extension() == ".tmp") found.push_back(entry.path().string());
    }
    return found;
}

uint32_t Crc32(const unsigned char* data, size_t size) {
    static const std::array<uint32_t, 256> table = [] {
        std::array<uint32_t, 256> t{};
        for (uint32_t i = 0; i < 256; ++i) {
            uint32_t c = i;
            for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
            t[i] = c;
        }
        return t;
    }();
    uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < size; ++i) c = table[(c ^ data[i]) & 0xFF] ^ (c >> 8);
    return c ^ 0xFFFFFFFFu;
}

// "" when `path` is a whole PNG: signature, IHDR first, every chunk's CRC right, IDAT present,
// IEND last with nothing after it. A torn or truncated write fails one of these.
std::string PngProblem(const fs::path& path) {
    const std::string bytes = Slurp(path);
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
    if (bytes.size() < 8 || bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0)
        return "no PNG signature";
    auto be32 = [&](size_t at) {
        return (uint32_t{p[at]} << 24) | (uint32_t{p[at + 1]} << 16) | (uint32_t{p[at + 2]} << 8) |
               p[at + 3];
    };
    bool idat = false;
    for (size_t at = 8, chunk = 0;; ++chunk) {
        if (at + 12 > bytes.size()) return "truncated before IEND";
        const uint32_t length = be32(at);
        if (length > bytes.size() - at - 12) return "truncated chunk";
        const std::string type = bytes.substr(at + 4, 4);
        if (chunk == 0 && type != "IHDR") return "IHDR is not first";
        if (Crc32(p + at + 4, length + 4) != be32(at + 8 + length)) return "bad CRC in " + type;
        idat = idat || type == "IDAT";
        at += 12 + length;
        if (type == "IEND") return !idat ? "no IDAT" : at != bytes.size() ? "bytes after IEND" : "";
    }
}

// A berrysynth process of our own, so that it can be killed at a chosen moment.
class Child {
  public:
    Child(const std::vector<std::string>& args, const fs::path& log) {
        std::vector<std::string> all = {BerrysynthBinary().string()};
        all.insert(all.end(), args.begin(), args.end());
        std::vector<char*> argv;
        for (std::string& a : all) argv.push_back(a.data());
        argv.push_back(nullptr);
        const std::string dir = SourceDir().string(), log_path = log.string();
        pid_ = fork();
        if (pid_ == 0) {
            const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            if (fd < 0 || ::chdir(dir.c_str()) != 0) _exit(126);
            ::dup2(fd, 1);
            ::dup2(fd, 2);
            ::execv(argv[0], argv.data());
            _exit(127);
        }
    }
    ~Child() {
        if (!status_) Kill();
    }

    bool Running() {
        if (status_) return false;
        int s;
        if (::waitpid(pid_, &s, WNOHANG) == pid_) status_ = s;
        return !status_;
    }
    // Returns the wait status.
    int Kill() {
        if (!status_) {
            ::kill(pid_, SIGKILL);
            int s;
            ::waitpid(pid_, &s, 0);
            status_ = s;
        }
        return *status_;
    }

  private:
    pid_t pid_ = -1;
    std::optional<int> status_;
};

class FaultTest : public ::testing::Test {
  protected:
    // The renderer takes the dataset's date from SOURCE_DATE_EPOCH, so that runs compare byte
    // for byte; popen and fork pass the environment on.
    void SetUp() override {
        if (const char* old = std::getenv("SOURCE_DATE_EPOCH")) old_epoch_ = old;
        ::setenv("SOURCE_DATE_EPOCH", "0", 1);
    }
    void TearDown() override {
        for (const fs::path& m : mounts_) ::umount2(m.c_str(), MNT_DETACH);
        if (old_epoch_) {
            ::setenv("SOURCE_DATE_EPOCH", old_epoch_->c_str(), 1);
        } else {
            ::unsetenv("SOURCE_DATE_EPOCH");
        }
    }

    // Mounts a tmpfs of `size` (e.g. "2m") at `dir`; the error text when that is not allowed.
    std::optional<std::string> MountTmpfs(const fs::path& dir, const std::string& size,
                                          unsigned long flags = 0) {
        fs::create_directories(dir);
        const std::string options = "size=" + size;
        if (::mount("tmpfs", dir.c_str(), "tmpfs", flags, options.c_str()) != 0) {
            return "mount -t tmpfs -o " + options + " " + dir.string() + ": " +
                   std::strerror(errno);
        }
        mounts_.push_back(dir);
        return std::nullopt;
    }

    std::vector<fs::path> mounts_;
    std::optional<std::string> old_epoch_;
};

std::string RenderArgs(const fs::path& out, int frames) {
    return std::string("render ") + kSpec + " -o " + Quoted(out) + " -n " + std::to_string(frames) +
           " --threads 2 -q";
}

// Kill when `records` frames are committed (0: as soon as the run is recorded in
// .berrysynth/run.json; -1: at once), then `after_s` later: start-up, the first frame and the
// final annotations.json are the moments most likely to be got wrong.
struct KillPoint {
    const char* name;
    int records;
    double after_s;
};

TEST_F(FaultTest, KillNineAtAnyMomentThenResumeEqualsAnUninterruptedRun) {
    constexpr int kFrames = 40;
    const fs::path scratch = ScratchDir();
    const fs::path reference = scratch / "reference";
    const CommandResult whole = RunBerrysynth(RenderArgs(reference, kFrames));
    ASSERT_EQ(whole.exit_code, 0) << whole.output;

    const KillPoint points[] = {{"start+0.3s", -1, 0.3},   {"recorded", 0, 0},
                                {"recorded+0.3s", 0, 0.3}, {"recorded+1.5s", 0, 1.5},
                                {"first_record", 1, 0},    {"all_records", kFrames, 0}};
    for (const KillPoint& point : points) {
        SCOPED_TRACE(point.name);
        const fs::path out = scratch / (std::string("killed_") + point.name);
        {
            Child child({"render", kSpec, "-o", out.string(), "-n", std::to_string(kFrames),
                         "--threads", "2", "-q"},
                        scratch / (std::string(point.name) + ".log"));
            auto reached = [&] {
                if (point.records < 0) return true;
                if (point.records == 0) return fs::exists(out / ".berrysynth" / "run.json");
                return CountRecords(out) >= static_cast<size_t>(point.records);
            };
            while (child.Running() && !reached()) {
                std::this_thread::sleep_for(std::chrono::microseconds(200));
            }
            const auto at = Clock::now();
            while (child.Running() &&
                   std::chrono::duration<double>(Clock::now() - at).count() < point.after_s) {
                std::this_thread::sleep_for(std::chrono::microseconds(200));
            }
            child.Kill();
        }
        const bool started = fs::exists(out / ".berrysynth" / "run.json");
        std::printf("[ killed   ] at %s: %s, %zu of %d frames committed\n", point.name,
                    started ? "run recorded" : "before the run was recorded", CountRecords(out),
                    kFrames);
        CommandResult again;
        if (started) {
            again = RunBerrysynth(RenderArgs(out, kFrames) + " --resume");
        } else {
            // Killed before the run was recorded: nothing may be left, so a plain rerun works.
            ASSERT_FALSE(fs::exists(out))
                << "killed before .berrysynth/run.json, yet " << out << " exists";
            again = RunBerrysynth(RenderArgs(out, kFrames));
        }
        ASSERT_EQ(again.exit_code, 0) << again.output;
        EXPECT_EQ(TreeDifference(reference, out), "")
            << "the resumed dataset differs from an uninterrupted run";
    }
}

// Issue 21 item 8: the frames a stopped run finished are a dataset that validate, stats, preview,
// report, train and eval read (from the journal, since annotations.json is written only at the end),
// each saying on stderr that the run is unfinished; --resume then ends as an uninterrupted run.
TEST_F(FaultTest, StoppedRunIsReadableThenResumeEqualsAnUninterruptedRun) {
    constexpr int kFrames = 16;
    const fs::path scratch = ScratchDir();
    const fs::path reference = scratch / "reference", out = scratch / "out";
    const CommandResult whole = RunBerrysynth(RenderArgs(reference, kFrames));
    ASSERT_EQ(whole.exit_code, 0) << whole.output;
    {
        Child child({"render", kSpec, "-o", out.string(), "-n", std::to_string(kFrames),
                     "--threads", "2", "-q"},
                    scratch / "render.log");
        while (child.Running() && CountRecords(out) < 4) {
            std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
        child.Kill();
    }
    ASSERT_FALSE(fs::exists(out / "annotations.json")) << "the run ended before it was killed";
    const std::vector<std::string> stems = RecordStems(out);
    const std::set<std::string> committed(stems.begin(), stems.end());
    const size_t finished = committed.size();
    ASSERT_GE(finished, 4u);
    ASSERT_LT(finished, static_cast<size_t>(kFrames));
    const std::string note = out.string() + ": unfinished run: " + std::to_string(finished) +
                             " of " + std::to_string(kFrames) +
                             " frames finished (annotations.json is written when `render "
                             "--resume` completes it)";
    const auto is_finished = [&](int64_t frame) {
        char stem[32];
        std::snprintf(stem, sizeof stem, "%06lld", static_cast<long long>(frame));
        return committed.count(stem) > 0;
    };
    // What the finished frames hold, from the uninterrupted run's annotations.json.
    const nlohmann::json all = nlohmann::json::parse(Slurp(reference / "annotations.json"));
    std::set<int64_t> finished_ids;
    for (const auto& im : all["images"]) {
        if (is_finished(im["frame_index"])) finished_ids.insert(im["id"].get<int64_t>());
    }
    size_t finished_annotations = 0;
    for (const auto& a : all["annotations"]) finished_annotations += finished_ids.count(a["image_id"]);
    ASSERT_EQ(finished_ids.size(), finished);

    // validate checks the finished frames, and exits 4: the dataset lacks frames. Its JSON goes
    // to stdout, the note to stderr.
    const fs::path err = scratch / "validate.err";
    const CommandResult json = RunShell("{ cd " + Quoted(SourceDir()) + " && " +
                                        Quoted(BerrysynthBinary()) + " validate --json " +
                                        Quoted(out) + " 2>" + Quoted(err) + "; }");
    EXPECT_EQ(json.exit_code, 4) << json.output;
    const nlohmann::json report = nlohmann::json::parse(json.output, nullptr, false);
    ASSERT_FALSE(report.is_discarded()) << json.output;
    EXPECT_EQ(report["images"], finished);
    EXPECT_EQ(report["annotations"], finished_annotations);
    EXPECT_EQ(report["problems"], nlohmann::json::array());
    EXPECT_EQ(report["unfinished"], nlohmann::json({{"finished", finished}, {"frame_count", kFrames}}));
    EXPECT_EQ(report["ok"], false);
    EXPECT_EQ(Slurp(err), note + "\n");
    const CommandResult validate = RunBerrysynth("validate " + Quoted(out));
    EXPECT_EQ(validate.exit_code, 4) << validate.output;
    EXPECT_NE(validate.output.find(note), std::string::npos) << validate.output;
    EXPECT_NE(validate.output.find(std::to_string(finished) + " images, " +
                                   std::to_string(finished_annotations) +
                                   " annotations, 0 problems; unfinished run: " +
                                   std::to_string(finished) + " of " + std::to_string(kFrames)),
              std::string::npos)
        << validate.output;

    // A wrong label in a finished frame is a problem, named by the record that holds it.
    const fs::path broken = scratch / "broken";
    fs::copy(out, broken, fs::copy_options::recursive);
    const fs::path record = broken / ".berrysynth" / "frames" / (stems.front() + ".json");
    std::string text = Slurp(record);
    const size_t at = text.find("\"area\":");
    ASSERT_NE(at, std::string::npos);
    text.insert(text.find_first_of("0123456789", at), "9");
    std::ofstream(record, std::ios::binary) << text;
    const CommandResult bad = RunBerrysynth("validate " + Quoted(broken));
    EXPECT_EQ(bad.exit_code, 4) << bad.output;
    EXPECT_NE(bad.output.find(".berrysynth/frames/" + stems.front() + ".json: id "),
              std::string::npos)
        << bad.output;

    const CommandResult stats = RunBerrysynth("stats " + Quoted(out) + " -o " + Quoted(scratch / "stats"));
    EXPECT_EQ(stats.exit_code, 0) << stats.output;
    EXPECT_NE(stats.output.find(note), std::string::npos) << stats.output;
    EXPECT_NE(stats.output.find("stats: " + std::to_string(finished) + " images, " +
                                std::to_string(finished_annotations) + " annotations"),
              std::string::npos)
        << stats.output;

    const fs::path sheet = scratch / "preview.png";
    const CommandResult preview = RunBerrysynth("preview " + Quoted(out) + " -o " + Quoted(sheet) + " --count 2 --panel-width 64");
    EXPECT_EQ(preview.exit_code, 0) << preview.output;
    EXPECT_NE(preview.output.find(note), std::string::npos) << preview.output;
    EXPECT_EQ(PngProblem(sheet), "");
    int64_t missing = 0;  // the first frame not finished
    while (is_finished(missing)) ++missing;
    const CommandResult absent = RunBerrysynth("preview " + Quoted(out) + " -o " + Quoted(scratch / "p2.png") + " --frames " + std::to_string(missing));
    EXPECT_EQ(absent.exit_code, 2) << absent.output;
    EXPECT_NE(absent.output.find("no finished frame with index " + std::to_string(missing)), std::string::npos) << absent.output;

    const CommandResult report_page = RunBerrysynth("report " + Quoted(out) + " -o " + Quoted(scratch / "report.html") + " --count 1 --panel-width 64");
    EXPECT_EQ(report_page.exit_code, 0) << report_page.output;
    EXPECT_NE(report_page.output.find(note), std::string::npos) << report_page.output;
    EXPECT_NE(Slurp(scratch / "report.html").find("Unfinished run:</strong> " + std::to_string(finished) + " of "), std::string::npos);

    const CommandResult train = RunBerrysynth("train " + Quoted(out) + " -o " + Quoted(scratch / "m.pt") +
                                              " --epochs 1 --input-size 32 --width 0.05 --threads 1");
    EXPECT_EQ(train.exit_code, 0) << train.output;
    EXPECT_NE(train.output.find(note), std::string::npos) << train.output;
    EXPECT_NE(train.output.find("berrysynth: " + std::to_string(finished) + " frames, "), std::string::npos) << train.output;
    const CommandResult eval = RunBerrysynth("eval " + Quoted(scratch / "m.pt") + " " + Quoted(out) + " -o " + Quoted(scratch / "eval") + " --threads 1 -q");
    EXPECT_EQ(eval.exit_code, 0) << eval.output;
    EXPECT_EQ(eval.output, note + "\n");

    // Reading changed nothing: --resume renders the rest and ends with the same bytes.
    const CommandResult resumed = RunBerrysynth(RenderArgs(out, kFrames) + " --resume");
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
    EXPECT_EQ(TreeDifference(reference, out), "");
    const CommandResult done = RunBerrysynth("validate " + Quoted(out));
    EXPECT_EQ(done.exit_code, 0) << done.output;
    EXPECT_EQ(done.output.find("unfinished"), std::string::npos) << done.output;
}

TEST_F(FaultTest, VanishedOutputParentExitsThree) {
    const CommandResult r = RunBerrysynth(RenderArgs("/proc/berrysynth/x", 1));
    EXPECT_EQ(r.exit_code, 3) << r.output;
    EXPECT_NE(r.output.find("/proc/berrysynth/x"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("No such file or directory"), std::string::npos) << r.output;
}

TEST_F(FaultTest, OutputUnderARegularFileExitsThree) {
    const fs::path file = ScratchDir() / "plain_file";
    std::ofstream(file) << "not a folder";
    const CommandResult r = RunBerrysynth(RenderArgs(file / "out", 1));
    EXPECT_EQ(r.exit_code, 3) << r.output;
    EXPECT_NE(r.output.find((file / "out").string()), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("Not a directory"), std::string::npos) << r.output;
    EXPECT_EQ(Slurp(file), "not a folder");
}

TEST_F(FaultTest, OutputFolderVanishingMidRunExitsThree) {
    const fs::path scratch = ScratchDir();
    const fs::path out = scratch / "out";
    Child child({"render", kSpec, "-o", out.string(), "-n", "40", "--threads", "2", "-q"},
                scratch / "render.log");
    while (child.Running() && CountRecords(out) < 2) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ASSERT_TRUE(child.Running()) << "the render ended before its folder could be removed: "
                                 << Slurp(scratch / "render.log");
    std::error_code ec;
    for (int i = 0; i < 100 && fs::exists(out); ++i) fs::remove_all(out, ec);  // races the writer
    const auto start = Clock::now();
    while (child.Running() && Clock::now() - start < std::chrono::seconds(120)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    const int status = child.Kill();
    const std::string log = Slurp(scratch / "render.log");
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status) << ": " << log;
    EXPECT_EQ(WEXITSTATUS(status), 3) << log;
    EXPECT_NE(log.find("No such file or directory"), std::string::npos) << log;
}

TEST_F(FaultTest, ReadOnlyOutputExitsThree) {
    const fs::path ro = ScratchDir() / "ro";
    if (const auto problem = MountTmpfs(ro, "1m", MS_RDONLY))
        GTEST_SKIP() << "cannot mount a tmpfs: " << *problem;
    const CommandResult r = RunBerrysynth(RenderArgs(ro / "out", 1));
    EXPECT_EQ(r.exit_code, 3) << r.output;
    EXPECT_NE(r.output.find("Read-only file system"), std::string::npos) << r.output;
}

TEST_F(FaultTest, DiskFullStopsCleanlyAndResumeWithSpaceCompletes) {
    constexpr int kFrames = 60;  // far more than 2 MiB holds
    const fs::path disk = ScratchDir() / "disk";
    if (const auto problem = MountTmpfs(disk, "2m"))
        GTEST_SKIP() << "cannot mount a tmpfs: " << *problem;
    const fs::path out = disk / "out";

    const CommandResult full = RunBerrysynth(RenderArgs(out, kFrames));
    EXPECT_EQ(full.exit_code, 3) << full.output;
    EXPECT_NE(full.output.find("No space left on device"), std::string::npos) << full.output;
    EXPECT_NE(full.output.find("--resume"), std::string::npos) << full.output;
    ASSERT_TRUE(fs::is_regular_file(out / ".berrysynth" / "run.json"));
    EXPECT_FALSE(fs::exists(out / "annotations.json")) << "a stopped run must not look complete";
    EXPECT_EQ(TmpFiles(out), std::vector<std::string>{});

    // Every committed frame is whole; annotations.json only appears at the end of a run.
    const std::vector<std::string> committed = RecordStems(out);
    std::printf("[ disk full] after %zu of %d frames\n", committed.size(), kFrames);
    EXPECT_GE(committed.size(), 1u) << "no frame fitted: the check below checked nothing";
    EXPECT_LT(committed.size(), static_cast<size_t>(kFrames));
    for (const std::string& stem : committed) {
        for (const char* folder : {"rgb", "depth", "instances"}) {
            const fs::path png = out / folder / (stem + ".png");
            ASSERT_TRUE(fs::is_regular_file(png)) << png;
            EXPECT_EQ(PngProblem(png), "") << png;
        }
    }

    ASSERT_EQ(::mount("tmpfs", disk.c_str(), "tmpfs", MS_REMOUNT, "size=256m"), 0)
        << std::strerror(errno);
    const CommandResult resumed = RunBerrysynth(RenderArgs(out, kFrames) + " --resume");
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
    const CommandResult validate = RunBerrysynth("validate " + Quoted(out));
    EXPECT_EQ(validate.exit_code, 0) << validate.output;
    EXPECT_NE(validate.output.find(std::to_string(kFrames) + " images"), std::string::npos)
        << validate.output;
    EXPECT_NE(validate.output.find(" 0 problems"), std::string::npos) << validate.output;
}

}  // namespace
}  // namespace berrysynth::testing
