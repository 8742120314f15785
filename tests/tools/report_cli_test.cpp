// stats, preview and report as a user runs them, on a dataset the CLI renders; the report is
// opened in headless Chromium to prove that it renders offline, with pictures and no errors.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "tests/test_paths.h"
#include "tests/tools/cli.h"

namespace berrysynth::testing {
namespace {

namespace fs = std::filesystem;

size_t Occurrences(const std::string& text, const std::string& what) {
    size_t n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

// A berry-shaped body of revolution about z: stem at z = +0.02, tip at z = -0.02 (metres).
void WriteBerryObj(const fs::path& path) {
    constexpr int kRings = 14, kSegments = 20;
    constexpr double kPi = 3.14159265358979323846;
    std::ostringstream obj;
    obj << "v 0 0 0.02\n";
    for (int i = 1; i < kRings; ++i) {
        const double t = static_cast<double>(i) / kRings;  // 0 at the stem, 1 at the tip
        const double z = 0.02 - 0.04 * t;
        const double r = 0.016 * std::pow(std::sin(kPi * t), 0.7) * (1.15 - 0.45 * t);
        for (int j = 0; j < kSegments; ++j) {
            const double a = 2 * kPi * j / kSegments;
            obj << "v " << r * std::cos(a) << " " << r * std::sin(a) << " " << z << "\n";
        }
    }
    obj << "v 0 0 -0.02\n";
    const int tip = 2 + (kRings - 1) * kSegments;
    auto ring = [](int i, int j) { return 2 + (i - 1) * kSegments + (j % kSegments); };
    for (int j = 0; j < kSegments; ++j)
        obj << "f 1 " << ring(1, j) << " " << ring(1, j + 1) << "\n";
    for (int i = 1; i + 1 < kRings; ++i) {
        for (int j = 0; j < kSegments; ++j) {
            obj << "f " << ring(i, j) << " " << ring(i + 1, j) << " " << ring(i + 1, j + 1) << "\n";
            obj << "f " << ring(i, j) << " " << ring(i + 1, j + 1) << " " << ring(i, j + 1) << "\n";
        }
    }
    for (int j = 0; j < kSegments; ++j)
        obj << "f " << ring(kRings - 1, j) << " " << tip << " " << ring(kRings - 1, j + 1) << "\n";
    Spit(path, obj.str());
}

// Three fruit in random directions in front of a camera looking along +y at a ground plane.
std::string TinySpec() {
    std::string fruit;
    for (const char* x : {"-0.08", "0.0", "0.08"}) {
        fruit +=
            std::string("  - mesh: berry.obj\n    stem: [0, 0, 0.02]\n    tip: [0, 0, -0.02]\n") +
            "    position: [{uniform: [" + x + ", " + x +
            "]}, {uniform: [-0.03, 0.03]}, {uniform: [0.25, 0.35]}]\n" +
            "    direction: [{uniform: [-1, 1]}, {uniform: [-1, 1]}, {uniform: [-1, 1]}]\n";
    }
    return "seed: 11\n"
           "frames: 4\n"
           "camera:\n"
           "  intrinsics: {width: 320, height: 240, fx: 300, fy: 300}\n"
           "  look_at: {eye: [0, -0.45, 0.3], target: [0, 0, 0.3], up: [0, 0, 1]}\n"
           "background:\n"
           "  color: [0.55, 0.7, 0.85]\n"
           "  ground: {color: [0.3, 0.22, 0.12], height_m: 0.15}\n"
           "lights:\n"
           "  - {type: directional, direction: [0.3, 0.6, -1]}\n"
           "fruit:\n" +
           fruit;
}

// A dataset rendered by the CLI into the test's scratch folder.
fs::path RenderTinyDataset() {
    const fs::path dir = ScratchDir();
    WriteBerryObj(dir / "berry.obj");
    Spit(dir / "tiny.yaml", TinySpec());
    const fs::path out = dir / "data";
    const CommandResult r = RunBerrysynth("render '" + (dir / "tiny.yaml").string() + "' -o '" +
                                          out.string() + "' -n 4 -q");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return out;
}

// ---- Just enough PNG to count a screenshot's colours: 8-bit RGB or RGBA, not interlaced.
// zlib comes from the system's libz.so.1 (always present on Debian), so the test needs no
// image library of its own.
using UncompressFn = int (*)(unsigned char*, unsigned long*, const unsigned char*, unsigned long);

uint32_t BigEndian(const std::string& s, size_t at) {
    return static_cast<uint32_t>(
        static_cast<uint8_t>(s[at]) << 24 | static_cast<uint8_t>(s[at + 1]) << 16 |
        static_cast<uint8_t>(s[at + 2]) << 8 | static_cast<uint8_t>(s[at + 3]));
}

struct Pixels {
    int width = 0, height = 0, channels = 0;
    std::vector<uint8_t> data;  // row-major, channels per pixel
};

std::optional<Pixels> DecodePng(const std::string& png, std::string& why) {
    if (png.size() < 8 || png.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0)
        return why = "not a PNG", std::nullopt;
    Pixels p;
    std::string idat;
    int bit_depth = 0, color_type = 0, interlace = 0;
    for (size_t at = 8; at + 8 <= png.size();) {
        const uint32_t length = BigEndian(png, at);
        const std::string type = png.substr(at + 4, 4);
        if (at + 12 + length > png.size()) return why = "truncated chunk", std::nullopt;
        if (type == "IHDR") {
            p.width = static_cast<int>(BigEndian(png, at + 8));
            p.height = static_cast<int>(BigEndian(png, at + 12));
            bit_depth = static_cast<uint8_t>(png[at + 16]);
            color_type = static_cast<uint8_t>(png[at + 17]);
            interlace = static_cast<uint8_t>(png[at + 20]);
        } else if (type == "IDAT") {
            idat += png.substr(at + 8, length);
        }
        at += 12 + length;
    }
    if (bit_depth != 8 || (color_type != 2 && color_type != 6) || interlace != 0) {
        return why = "unsupported PNG (depth " + std::to_string(bit_depth) + ", colour type " +
                     std::to_string(color_type) + ")",
               std::nullopt;
    }
    p.channels = color_type == 6 ? 4 : 3;
    void* zlib = dlopen("libz.so.1", RTLD_NOW);
    if (zlib == nullptr) return why = "cannot load libz.so.1", std::nullopt;
    const auto uncompress = reinterpret_cast<UncompressFn>(dlsym(zlib, "uncompress"));
    if (uncompress == nullptr) return why = "libz.so.1 has no uncompress", std::nullopt;
    const size_t stride = static_cast<size_t>(p.width) * p.channels;
    std::vector<uint8_t> raw(p.height * (stride + 1));
    unsigned long raw_size = raw.size();
    const int rc = uncompress(raw.data(), &raw_size,
                              reinterpret_cast<const unsigned char*>(idat.data()), idat.size());
    if (rc != 0 || raw_size != raw.size())
        return why = "inflate failed (" + std::to_string(rc) + ")", std::nullopt;
    p.data.resize(p.height * stride);
    const int bpp = p.channels;
    for (int y = 0; y < p.height; ++y) {
        const uint8_t filter = raw[y * (stride + 1)];
        const uint8_t* in = &raw[y * (stride + 1) + 1];
        uint8_t* out = &p.data[y * stride];
        const uint8_t* up = y > 0 ? &p.data[(y - 1) * stride] : nullptr;
        for (size_t i = 0; i < stride; ++i) {
            const int a = i >= static_cast<size_t>(bpp) ? out[i - bpp] : 0;
            const int b = up ? up[i] : 0;
            const int c = up && i >= static_cast<size_t>(bpp) ? up[i - bpp] : 0;
            int predictor = 0;
            switch (filter) {
                case 0:
                    predictor = 0;
                    break;
                case 1:
                    predictor = a;
                    break;
                case 2:
                    predictor = b;
                    break;
                case 3:
                    predictor = (a + b) / 2;
                    break;
                case 4: {
                    const int pa = std::abs(b - c), pb = std::abs(a - c),
                              pc = std::abs(a + b - 2 * c);
                    predictor = pa <= pb && pa <= pc ? a : (pb <= pc ? b : c);
                    break;
                }
                default:
                    return why = "bad PNG filter " + std::to_string(filter), std::nullopt;
            }
            out[i] = static_cast<uint8_t>(in[i] + predictor);
        }
    }
    return p;
}

int DistinctColors(const Pixels& p) {
    std::set<uint32_t> colors;
    for (size_t i = 0; i + 2 < p.data.size(); i += p.channels)
        colors.insert(p.data[i] << 16 | p.data[i + 1] << 8 | p.data[i + 2]);
    return static_cast<int>(colors.size());
}

int PixelsNear(const Pixels& p, int r, int g, int b) {
    int n = 0;
    for (size_t i = 0; i + 2 < p.data.size(); i += p.channels) {
        n += std::abs(p.data[i] - r) < 8 && std::abs(p.data[i + 1] - g) < 8 &&
             std::abs(p.data[i + 2] - b) < 8;
    }
    return n;
}

std::string ChromiumCommand(const fs::path& profile) {
    // Headless, offline and quiet: no first-run, sync, component or background network traffic.
    return "chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
           "--disable-background-networking "
           "--disable-component-update --disable-sync --user-data-dir='" +
           profile.string() + "' ";
}

TEST(ReportCliTest, StatsWritesJsonAndPlots) {
    const fs::path data = RenderTinyDataset();
    const fs::path out = data.parent_path() / "stats";
    const CommandResult r =
        RunBerrysynth("stats '" + data.string() + "' -o '" + out.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("stats: 4 images, 12 annotations, 12 fruit"), std::string::npos)
        << r.output;
    for (const char* f : {"stats.json", "categories.png", "fruit_per_image.png", "visibility.png",
                          "distance.png", "size.png", "coverage.png"}) {
        EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
        EXPECT_GT(fs::file_size(out / f), 1000u) << f;
    }
    const std::string json = Slurp(out / "stats.json");
    EXPECT_NE(json.find("\"images\": 4"), std::string::npos) << json.substr(0, 400);
    EXPECT_NE(json.find("\"occupied_sphere_fraction\""), std::string::npos);
}

TEST(ReportCliTest, PreviewDrawsTheChosenFrames) {
    const fs::path data = RenderTinyDataset();
    const fs::path png = data.parent_path() / "sheets" / "preview.png";
    const CommandResult r =
        RunBerrysynth("preview '" + data.string() + "' -o '" + png.string() + "' --frames 0,3");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("preview: 2 frames"), std::string::npos) << r.output;
    std::string why;
    const auto pixels = DecodePng(Slurp(png), why);
    ASSERT_TRUE(pixels) << why;  // OpenCV writes 8-bit RGB PNGs
    EXPECT_EQ(pixels->width, 3 * 480 + 40);
    EXPECT_GT(DistinctColors(*pixels), 1000);

    const CommandResult spread =
        RunBerrysynth("preview '" + data.string() + "' -o '" + png.string() + "' --count 3");
    EXPECT_EQ(spread.exit_code, 0) << spread.output;
    EXPECT_NE(spread.output.find("preview: 3 frames"), std::string::npos) << spread.output;
}

TEST(ReportCliTest, PreviewNamesAFrameThatIsNotThere) {
    const fs::path data = RenderTinyDataset();
    const CommandResult r =
        RunBerrysynth("preview '" + data.string() + "' -o '" +
                      (data.parent_path() / "p.png").string() + "' --frames 99");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("no frame with index 99 (frames run from 0 to 3)"), std::string::npos)
        << r.output;
    EXPECT_EQ(
        RunBerrysynth("preview '" + data.string() + "' -o x.png --frames 1 --count 2").exit_code,
        1);
    EXPECT_EQ(
        RunBerrysynth("stats '" + (data.parent_path() / "nowhere").string() + "' -o x").exit_code,
        2);
}

TEST(ReportCliTest, ReportIsOneSelfContainedPageThatChromiumRenders) {
    const fs::path data = RenderTinyDataset();
    const fs::path dir = data.parent_path();
    const fs::path html = dir / "report.html";
    const CommandResult r =
        RunBerrysynth("report '" + data.string() + "' -o '" + html.string() + "' --count 3");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::string page = Slurp(html);
    // Six plots (mesh fruit carry no shape or ripeness labels), the legend and three gallery rows.
    EXPECT_EQ(Occurrences(page, "<img src=\"data:image/png;base64,"), 10u);
    EXPECT_EQ(Occurrences(page, "<img "), 10u);
    EXPECT_EQ(page.find("<script"), std::string::npos);
    // Nothing to fetch: every source is a data URI, no stylesheet link, no url() in the CSS.
    EXPECT_EQ(Occurrences(page, "src=\""), Occurrences(page, "src=\"data:image/png;base64,"));
    EXPECT_EQ(page.find("<link"), std::string::npos);
    EXPECT_EQ(page.find("url("), std::string::npos);
    EXPECT_EQ(page.find("http"), std::string::npos);
    EXPECT_NE(page.find("Orientation coverage"), std::string::npos);

    ASSERT_EQ(RunShell("command -v chromium").exit_code, 0)
        << "chromium is not installed: run tools/setup-deps";
    const fs::path shot = dir / "report.png";
    const CommandResult chromium = RunShell(
        "cd '" + dir.string() + "' && timeout 120 " + ChromiumCommand(dir / "profile") +
        "--enable-logging=stderr --v=0 --hide-scrollbars --window-size=1200,2000 --screenshot='" +
        shot.string() + "' 'file://" + html.string() + "'");
    ASSERT_EQ(chromium.exit_code, 0) << chromium.output;
    EXPECT_EQ(chromium.output.find("CONSOLE"), std::string::npos) << chromium.output;
    EXPECT_EQ(chromium.output.find("Uncaught"), std::string::npos) << chromium.output;
    EXPECT_EQ(chromium.output.find("ERR_FILE_NOT_FOUND"), std::string::npos) << chromium.output;
    std::string why;
    const auto pixels = DecodePng(Slurp(shot), why);
    ASSERT_TRUE(pixels) << why;
    EXPECT_EQ(pixels->width, 1200);
    EXPECT_EQ(pixels->height, 2000);
    // The first screen holds the tables and the coverage map. A page whose images failed to
    // decode still has a few hundred colours (text, broken-image icons), so the check also
    // looks for the plots' own bar colour, which only a decoded plot puts on the screen.
    EXPECT_GT(DistinctColors(*pixels), 600);
    EXPECT_GT(PixelsNear(*pixels, 31, 119, 180), 5000);  // tab:blue bars of the category plot

    // The DOM Chromium built holds every image: none was dropped as malformed.
    const CommandResult dom = RunShell("timeout 120 " + ChromiumCommand(dir / "profile-dom") +
                                       "--dump-dom 'file://" + html.string() + "'");
    ASSERT_EQ(dom.exit_code, 0) << dom.output.substr(0, 2000);
    EXPECT_EQ(Occurrences(dom.output, "<img src=\"data:image/png;base64,"), 10u);
    EXPECT_NE(dom.output.find("berrysynth dataset report"), std::string::npos);
}

}  // namespace
}  // namespace berrysynth::testing
