#include "renderer/stereo_depth.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "renderer/renderer.h"
#include "scene/camera_presets.h"
#include "tests/renderer/test_scenes.h"

namespace berrysynth::renderer {
namespace {

// The D435's depth stream at 848x480 (f ≈ 433 px, B = 50 mm, Min-Z ≈ 0.172 m).
const scene::RealSensePreset& D435() {
    static const scene::RealSensePreset p = *scene::FindRealSensePreset("d435", 848, 480);
    return p;
}

std::shared_ptr<const scene::Asset> MeshAsset(scene::Mesh mesh, uint32_t id, const char* name,
                                              const Eigen::Vector3f& rgb) {
    scene::Asset a;
    a.id = id;
    a.name = name;
    mesh.colors.assign(mesh.positions.size(), rgb);
    scene::ComputeVertexNormals(mesh);
    a.mesh = std::move(mesh);
    return std::make_shared<const scene::Asset>(std::move(a));
}

// A square of side `size_m` in the object's z = 0 plane, facing -z (the camera).
std::shared_ptr<const scene::Asset> QuadAsset(double size_m, uint32_t id) {
    scene::Mesh m;
    const float h = static_cast<float>(size_m / 2);
    m.positions = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
    m.triangles = {{0, 2, 1}, {0, 3, 2}};
    return MeshAsset(std::move(m), id, "test:quad", {0.35f, 0.3f, 0.25f});
}

// An axis-aligned box centred on the object origin.
std::shared_ptr<const scene::Asset> BoxAsset(const Eigen::Vector3f& size_m, uint32_t id) {
    scene::Mesh m;
    const Eigen::Vector3f h = size_m / 2;
    for (int c = 0; c < 8; ++c) {
        m.positions.push_back(
            {c & 1 ? h.x() : -h.x(), c & 2 ? h.y() : -h.y(), c & 4 ? h.z() : -h.z()});
    }
    m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    return MeshAsset(std::move(m), id, "test:box", {0.2f, 0.4f, 0.15f});
}

scene::Instance At(std::shared_ptr<const scene::Asset> asset, const Eigen::Vector3d& p, uint16_t id,
                   scene::Category category = scene::Category::kGround,
                   const Eigen::Matrix3d& r = Eigen::Matrix3d::Identity()) {
    scene::Instance inst;
    inst.asset = std::move(asset);
    inst.world_from_object.linear() = r;
    inst.world_from_object.translation() = p;
    inst.instance_id = id;
    inst.category = category;
    return inst;
}

// The depth camera at the world origin looking along +z, with a wall filling the view at z.
scene::FrameDescription WallFrame(double wall_z_m) {
    scene::FrameDescription frame = testing::AxisFrame();
    frame.camera = D435().depth;
    frame.seed = 11;
    frame.instances.push_back(At(QuadAsset(40 * wall_z_m, 1), {0, 0, wall_z_m}, 1));
    return frame;
}

struct Pipeline {
    Renderer renderer{2};
    RenderedFrame left;

    StereoDepthResult Run(const scene::FrameDescription& frame, const StereoDepthParams& params,
                          uint64_t seed) {
        left = renderer.Render(frame);
        return ApplyStereoDepthModel({left.depth_m, left.color_bgr}, params, seed);
    }
};

StereoDepthParams Defaults() {
    return StereoDepthParams::ForRealSense(D435().camera, D435().depth);
}

double Median(std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

TEST(StereoDepthTest, FlatWallRmsFollowsIntelsModel) {
    Pipeline pipe;
    const StereoDepthParams params = Defaults();
    for (const double z : {0.5, 1.0, 2.0}) {
        const StereoDepthResult out = pipe.Run(WallFrame(z), params, 1234);
        const double expected_m = z * z * params.subpixel_px / (params.fx_px * params.baseline_m);
        double sum2 = 0;
        int64_t n = 0;
        for (int y = 0; y < out.depth_m.rows; ++y) {
            for (int x = 0; x < out.depth_m.cols; ++x) {
                const float measured = out.depth_m.at<float>(y, x);
                if (measured <= 0) continue;
                const double e = measured - pipe.left.depth_m.at<float>(y, x);
                sum2 += e * e;
                ++n;
            }
        }
        const double rms_m = std::sqrt(sum2 / n);
        std::printf(
            "wall at %.1f m: depth RMS %.3f mm, Z^2 s / (f B) = %.3f mm (ratio %.3f, %lld px)\n", z,
            rms_m * 1e3, expected_m * 1e3, rms_m / expected_m, static_cast<long long>(n));
        EXPECT_NEAR(rms_m / expected_m, 1.0, 0.10) << "at " << z << " m";
        EXPECT_GT(n, out.depth_m.total() / 2);
    }
}

// The renderer measures with the settings drawn for the frame (sensor.stereo): a wall's depth
// RMS follows the frame's subpixel_px, not the default's.
TEST(StereoDepthTest, RendererUsesTheFramesStereoSettings) {
    Renderer renderer(2);
    const double z = 1.0;
    for (const double subpixel : {0.08, 0.3}) {
        scene::FrameDescription frame = WallFrame(z);
        frame.stereo_depth = scene::FrameDescription::StereoDepth{D435().camera, D435().depth,
                                                                  scene::DepthAlignment::kDepth};
        frame.stereo_depth->model.subpixel_px = subpixel;
        const cv::Mat depth_m = renderer.Render(frame).depth_m;
        double sum2 = 0;
        int64_t n = 0;
        for (int y = 0; y < depth_m.rows; ++y) {
            for (int x = 0; x < depth_m.cols; ++x) {
                const float measured = depth_m.at<float>(y, x);
                if (measured <= 0) continue;
                sum2 += (measured - z) * (measured - z);
                ++n;
            }
        }
        const StereoDepthParams p = StereoDepthParams::ForFrame(*frame.stereo_depth);
        EXPECT_EQ(p.subpixel_px, subpixel);
        const double expected_m = z * z * subpixel / (p.fx_px * p.baseline_m);
        EXPECT_NEAR(std::sqrt(sum2 / n) / expected_m, 1.0, 0.1) << "subpixel_px " << subpixel;
        EXPECT_GT(n, depth_m.total() / 2);
    }
}

TEST(StereoDepthTest, InvalidBandIsTheDisparityWide) {
    Pipeline pipe;
    const StereoDepthParams params = Defaults();
    for (const double z : {0.5, 1.0, 2.0}) {
        const StereoDepthResult out = pipe.Run(WallFrame(z), params, 99);
        std::vector<double> widths;
        for (int y = 0; y < out.depth_m.rows; ++y) {
            int x = 0;
            while (x < out.depth_m.cols && out.depth_m.at<float>(y, x) == 0) ++x;
            widths.push_back(x);
        }
        const double predicted = params.fx_px * params.baseline_m / z;
        const double measured = Median(widths);
        std::printf("wall at %.1f m: invalid band %.0f px, f B / Z = %.2f px\n", z, measured,
                    predicted);
        EXPECT_NEAR(measured, predicted, 2.0) << "at " << z << " m";
        // Nothing but the band there: no shadow, and the first valid column has depth.
        EXPECT_EQ(out.reason.at<uint8_t>(240, 0), static_cast<uint8_t>(DepthInvalid::kBand));
    }
}

// Runs of invalid pixels next to the box's left and right edges, per row through the box.
struct Shadow {
    double left_px, right_px;
};

Shadow MeasureShadow(const cv::Mat& ideal, const cv::Mat& measured, double split_z_m, int y0,
                     int y1) {
    std::vector<double> left, right;
    for (int y = y0; y < y1; ++y) {
        int first = -1, last = -1;
        for (int x = 0; x < ideal.cols; ++x) {
            if (ideal.at<float>(y, x) > 0 && ideal.at<float>(y, x) < split_z_m) {
                if (first < 0) first = x;
                last = x;
            }
        }
        if (first < 0) continue;
        int l = 0, r = 0;
        while (first - 1 - l >= 0 && measured.at<float>(y, first - 1 - l) == 0) ++l;
        while (last + 1 + r < ideal.cols && measured.at<float>(y, last + 1 + r) == 0) ++r;
        left.push_back(l);
        right.push_back(r);
    }
    EXPECT_FALSE(left.empty());
    if (left.empty()) return {0, 0};
    return {Median(left), Median(right)};
}

TEST(StereoDepthTest, BoxCastsAShadowOnItsLeft) {
    Pipeline pipe;
    const StereoDepthParams params = Defaults();
    for (const auto& [z_fg, z_bg] :
         std::vector<std::pair<double, double>>{{0.5, 1.0}, {0.4, 1.5}, {0.8, 1.2}}) {
        scene::FrameDescription frame = WallFrame(z_bg);
        // A thin box whose front face is at z_fg.
        frame.instances.push_back(At(BoxAsset({0.2f, 0.2f, 0.01f}, 2), {0.02, 0, z_fg + 0.005}, 2));
        const StereoDepthResult out = pipe.Run(frame, params, 5);
        const double predicted = params.fx_px * params.baseline_m * (1 / z_fg - 1 / z_bg);
        const int half_px = static_cast<int>(0.08 / z_fg * params.fx_px);
        const Shadow s = MeasureShadow(pipe.left.depth_m, out.depth_m, 0.5 * (z_fg + z_bg),
                                       240 - half_px, 240 + half_px);
        std::printf(
            "box at %.1f m before a wall at %.1f m: shadow %.0f px left, %.0f px right; "
            "f B (1/Zfg - 1/Zbg) = %.2f px\n",
            z_fg, z_bg, s.left_px, s.right_px, predicted);
        EXPECT_NEAR(s.left_px, predicted, 2.0);
        EXPECT_LE(s.right_px, 1.0);  // only edge dropouts on the right
    }
}

TEST(StereoDepthTest, NothingNearerThanMinZHasDepth) {
    Pipeline pipe;
    const StereoDepthParams params = Defaults();
    const double min_z = D435().MinZM();
    EXPECT_NEAR(min_z, params.fx_px * params.baseline_m / 126, 1e-12);
    // A wall turned 55° about the vertical axis through z = 0.25 m sweeps from ~0.1 m to ~1 m.
    scene::FrameDescription frame = WallFrame(0.25);
    frame.instances[0] = At(QuadAsset(3, 1), {0, 0, 0.25}, 1, scene::Category::kGround,
                            Eigen::AngleAxisd(55 * std::numbers::pi / 180, Eigen::Vector3d::UnitY())
                                .toRotationMatrix());
    // And a ball entirely nearer than Min-Z.
    frame.instances.push_back(At(testing::SphereAsset(0.01, 24, 32, 3), {0.0, 0.04, 0.14}, 3));
    const StereoDepthResult out = pipe.Run(frame, params, 77);
    int64_t near_ideal = 0, near_valid = 0, beyond = 0, beyond_valid = 0, ball = 0, ball_valid = 0;
    float nearest_measured = 1e9f;
    for (int y = 0; y < out.depth_m.rows; ++y) {
        for (int x = 0; x < out.depth_m.cols; ++x) {
            const float ideal = pipe.left.depth_m.at<float>(y, x),
                        measured = out.depth_m.at<float>(y, x);
            if (measured > 0) nearest_measured = std::min(nearest_measured, measured);
            if (pipe.left.instance_ids.at<uint16_t>(y, x) == 3) ++ball, ball_valid += measured > 0;
            if (ideal > 0 && ideal < min_z) ++near_ideal, near_valid += measured > 0;
            if (ideal > 1.05 * min_z && ideal < 0.5 && x > 130)
                ++beyond, beyond_valid += measured > 0;
        }
    }
    std::printf(
        "Min-Z %.4f m: nearest measured %.4f m; %lld px nearer in truth (%lld with depth); "
        "%lld/%lld px valid just beyond; ball %lld px, %lld with depth\n",
        min_z, nearest_measured, static_cast<long long>(near_ideal),
        static_cast<long long>(near_valid), static_cast<long long>(beyond_valid),
        static_cast<long long>(beyond), static_cast<long long>(ball),
        static_cast<long long>(ball_valid));
    EXPECT_GE(nearest_measured, static_cast<float>(min_z));  // d' = 126 exactly is Min-Z itself
    EXPECT_GT(near_ideal, 1000);
    EXPECT_EQ(near_valid, 0);
    EXPECT_GT(ball, 100);
    EXPECT_EQ(ball_valid, 0);
    EXPECT_GT(beyond_valid, 0.9 * beyond);  // not vacuous: depth does start right after Min-Z
}

TEST(StereoDepthTest, OffReturnsTheIdealDepth) {
    Pipeline pipe;
    scene::FrameDescription frame = WallFrame(1.0);
    frame.instances.push_back(At(BoxAsset({0.2f, 0.2f, 0.01f}, 2), {0.0, 0, 0.1}, 2));
    const StereoDepthResult out = pipe.Run(frame, StereoDepthParams::Off(), 5);
    EXPECT_EQ(cv::norm(out.depth_m, pipe.left.depth_m, cv::NORM_INF), 0);
}

// ---- the model alone, on synthetic buffers ------------------------------------------------------

StereoDepthInput Flat(int width, int height, float z_m, const cv::Vec3b& bgr) {
    StereoDepthInput in;
    in.left_depth_m = cv::Mat(height, width, CV_32F, cv::Scalar(z_m));
    in.color_bgr = cv::Mat(height, width, CV_8UC3, cv::Scalar(bgr[0], bgr[1], bgr[2]));
    return in;
}

struct Stats {
    double valid_fraction = 0, rms_m = 0;
};

Stats Measure(const StereoDepthResult& out, float z_m, int x0) {
    int64_t n = 0, valid = 0;
    double sum2 = 0;
    for (int y = 0; y < out.depth_m.rows; ++y) {
        for (int x = x0; x < out.depth_m.cols; ++x) {
            ++n;
            const float m = out.depth_m.at<float>(y, x);
            if (m <= 0) continue;
            ++valid;
            sum2 += (m - z_m) * (m - z_m);
        }
    }
    return {static_cast<double>(valid) / n, std::sqrt(sum2 / std::max<int64_t>(valid, 1))};
}

TEST(StereoDepthModelTest, SeedDecidesEverything) {
    const StereoDepthInput in = Flat(200, 100, 0.8f, {120, 120, 120});
    const StereoDepthParams p = Defaults();
    const StereoDepthResult a = ApplyStereoDepthModel(in, p, 1),
                            b = ApplyStereoDepthModel(in, p, 1);
    const StereoDepthResult c = ApplyStereoDepthModel(in, p, 2);
    EXPECT_EQ(cv::norm(a.depth_m, b.depth_m, cv::NORM_INF), 0);
    EXPECT_GT(cv::norm(a.depth_m, c.depth_m, cv::NORM_INF), 0);
    // Changing a dropout probability leaves the other pixels' noise alone.
    StereoDepthParams q = p;
    q.speckle_dropout_probability = 0.2;
    const StereoDepthResult d = ApplyStereoDepthModel(in, q, 1);
    for (int y = 0; y < 100; ++y) {
        for (int x = 0; x < 200; ++x) {
            if (d.depth_m.at<float>(y, x) > 0) {
                ASSERT_EQ(d.depth_m.at<float>(y, x), a.depth_m.at<float>(y, x));
            }
        }
    }
}

// The occlusion test maps the left disparity into the right image. A surface that recedes to the
// right stretches there (1.8 columns a pixel here), so its pixels alone would leave gaps that the
// background behind it shows through; neighbours on one surface cover the columns between them.
TEST(StereoDepthModelTest, RecedingOccluderShadowsItsWholeBand) {
    const StereoDepthParams p = Defaults();
    const double fb = p.fx_px * p.baseline_m;
    StereoDepthInput in;
    in.left_depth_m = cv::Mat(4, 200, CV_32F, cv::Scalar(fb / 10));  // a wall at disparity 10
    for (int x = 100; x < 140; ++x) in.left_depth_m.col(x).setTo(fb / (60 - 0.8 * (x - 100)));
    // The occluder lands on right columns 40 to 110.2: the wall's pixels 50-99 (at x - 10) are
    // behind it there, 10-49 and 140 on are not.
    const StereoDepthResult out = ApplyStereoDepthModel(in, p, 4);
    for (int y = 0; y < 4; ++y) {
        for (int x = 10; x < 200; ++x) {
            if (x >= 100 && x < 140) continue;
            const bool occluded = out.reason.at<uint8_t>(y, x) == static_cast<uint8_t>(DepthInvalid::kOccluded);
            EXPECT_EQ(occluded, x >= 50 && x < 100) << "wall pixel " << x << " of row " << y;
        }
    }
}

TEST(StereoDepthModelTest, DarkAndSpecularPixelsDropOutAndScatterMore) {
    StereoDepthParams p = Defaults();
    p.speckle_dropout_probability = 0;
    const float z = 1.0f;
    const double sigma_m = z * z * p.subpixel_px / (p.fx_px * p.baseline_m);
    const int x0 = 100;  // past the band
    const Stats mid =
        Measure(ApplyStereoDepthModel(Flat(600, 300, z, {120, 120, 120}), p, 3), z, x0);
    const Stats dark = Measure(ApplyStereoDepthModel(Flat(600, 300, z, {5, 5, 10}), p, 3), z, x0);
    const Stats shiny =
        Measure(ApplyStereoDepthModel(Flat(600, 300, z, {255, 255, 255}), p, 3), z, x0);
    std::printf(
        "valid / RMS: mid %.3f / %.2f mm, dark %.3f / %.2f mm, specular %.3f / %.2f mm (sigma %.2f "
        "mm)\n",
        mid.valid_fraction, mid.rms_m * 1e3, dark.valid_fraction, dark.rms_m * 1e3,
        shiny.valid_fraction, shiny.rms_m * 1e3, sigma_m * 1e3);
    EXPECT_NEAR(mid.valid_fraction, 1.0, 1e-9);
    EXPECT_NEAR(dark.valid_fraction, 1 - p.dark_dropout_probability, 0.01);
    EXPECT_NEAR(shiny.valid_fraction, 1 - p.specular_dropout_probability, 0.01);
    EXPECT_NEAR(mid.rms_m / sigma_m, 1.0, 0.05);
    EXPECT_NEAR(dark.rms_m / sigma_m, p.dark_subpixel_factor, 0.1 * p.dark_subpixel_factor);
    EXPECT_NEAR(shiny.rms_m / sigma_m, p.specular_subpixel_factor,
                0.1 * p.specular_subpixel_factor);
}

TEST(StereoDepthModelTest, SpeckleDropoutRate) {
    StereoDepthParams p = Defaults();
    p.speckle_dropout_probability = 0.02;
    const Stats s =
        Measure(ApplyStereoDepthModel(Flat(600, 300, 1.0f, {120, 120, 120}), p, 8), 1.0f, 100);
    EXPECT_NEAR(s.valid_fraction, 0.98, 0.002);
}

TEST(StereoDepthModelTest, EdgesDropOrFly) {
    // A step from 1 m (left) to 0.5 m (right) at column 300; no occlusion test, so only the edge
    // rule acts there.
    StereoDepthParams p = Defaults();
    p.occlusion = false;
    p.speckle_dropout_probability = 0;
    p.subpixel_px = 0;
    StereoDepthInput in = Flat(600, 400, 1.0f, {120, 120, 120});
    in.left_depth_m(cv::Rect(300, 0, 300, 400)).setTo(0.5f);
    const StereoDepthResult out = ApplyStereoDepthModel(in, p, 4);
    int64_t edge = 0, dropped = 0, flying = 0;
    for (int y = 0; y < 400; ++y) {
        for (int x = 299; x <= 300; ++x) {
            ++edge;
            const float m = out.depth_m.at<float>(y, x);
            if (m == 0) {
                ++dropped;
                EXPECT_EQ(out.reason.at<uint8_t>(y, x), static_cast<uint8_t>(DepthInvalid::kEdge));
            } else if (std::abs(m - in.left_depth_m.at<float>(y, x)) > 1e-3) {
                ++flying;
                EXPECT_GT(m, 0.5f - 1e-4f);
                EXPECT_LT(m, 1.0f + 1e-4f);
            }
        }
        // Away from the step nothing changes (no noise in this test).
        EXPECT_NEAR(out.depth_m.at<float>(y, 250), 1.0f, 1e-3);
        EXPECT_NEAR(out.depth_m.at<float>(y, 350), 0.5f, 1e-3);
    }
    const double drop_rate = static_cast<double>(dropped) / edge;
    const double fly_rate = static_cast<double>(flying) / (edge - dropped);
    std::printf("edge pixels: %.3f dropped, %.3f of the rest flying\n", drop_rate, fly_rate);
    EXPECT_NEAR(drop_rate, p.edge_dropout_probability, 0.05);
    EXPECT_NEAR(fly_rate, p.flying_pixel_probability, 0.06);
}

// ---- pictures -----------------------------------------------------------------------------------

// Depth to colour (a perceptually ordered blue-green-yellow-red ramp); 0 → black.
cv::Vec3b DepthColor(float z_m, float near_m, float far_m) {
    if (!(z_m > 0)) return {0, 0, 0};
    const float t = std::clamp((z_m - near_m) / (far_m - near_m), 0.0f, 1.0f);
    // Piecewise-linear approximation of "turbo": dark blue, cyan, green, yellow, red.
    static const float stops[5][3] = {{0.19f, 0.07f, 0.23f},
                                      {0.1f, 0.6f, 0.95f},
                                      {0.3f, 0.95f, 0.4f},
                                      {0.98f, 0.75f, 0.15f},
                                      {0.75f, 0.08f, 0.02f}};
    const float s = t * 4;
    const int i = std::min(3, static_cast<int>(s));
    const float a = s - i;
    cv::Vec3b out;
    for (int c = 0; c < 3; ++c) {
        const float v = stops[i][c] + a * (stops[i + 1][c] - stops[i][c]);
        out[2 - c] = static_cast<uint8_t>(std::lround(255 * v));
    }
    return out;
}

cv::Vec3b ReasonColor(uint8_t reason) {
    switch (static_cast<DepthInvalid>(reason)) {
        case DepthInvalid::kValid:
            return {90, 90, 90};
        case DepthInvalid::kNoSurface:
            return {0, 0, 0};
        case DepthInvalid::kBand:
            return {200, 80, 40};  // blue
        case DepthInvalid::kOccluded:
            return {40, 40, 220};  // red
        case DepthInvalid::kEdge:
            return {40, 220, 220};  // yellow
        case DepthInvalid::kSpeckle:
            return {255, 255, 255};
        case DepthInvalid::kDark:
            return {200, 40, 200};  // magenta
        case DepthInvalid::kSpecular:
            return {40, 200, 40};  // green
        case DepthInvalid::kTooNear:
            return {230, 200, 40};  // cyan
        case DepthInvalid::kTooFar:
            return {120, 0, 60};
    }
    return {0, 0, 0};
}

std::shared_ptr<const scene::Asset> Recolored(const std::shared_ptr<const scene::Asset>& asset,
                                              const Eigen::Vector3f& rgb, uint32_t id) {
    scene::Asset a = *asset;
    a.id = id;
    a.mesh.colors.assign(a.mesh.positions.size(), rgb);
    return std::make_shared<const scene::Asset>(std::move(a));
}

// Ideal | modelled depth | why pixels are invalid | colour, as one picture per scene, when
// BERRYSYNTH_CAMERA_PICS names a folder.
TEST(StereoDepthTest, Pictures) {
    const char* dir = std::getenv("BERRYSYNTH_CAMERA_PICS");
    if (dir == nullptr) GTEST_SKIP() << "set BERRYSYNTH_CAMERA_PICS to a folder to get pictures";
    std::filesystem::create_directories(dir);
    Pipeline pipe;
    // Berries on a table before a wall: one nearly black, one white and lit head-on (saturates),
    // one closer than Min-Z.
    scene::FrameDescription frame = WallFrame(1.2);
    frame.instances.push_back(
        At(QuadAsset(2.0, 4), {0, 0.15, 1.0}, 4, scene::Category::kGround,
           Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix()));
    frame.instances.push_back(At(BoxAsset({0.15f, 0.25f, 0.1f}, 2), {-0.25, 0.0, 0.75}, 2));
    uint16_t id = 10;
    for (const auto& [p, r] :
         std::vector<std::pair<Eigen::Vector3d, double>>{{{0.0, 0.05, 0.45}, 0.03},
                                                         {{0.12, 0.08, 0.5}, 0.025},
                                                         {{-0.08, 0.1, 0.38}, 0.02},
                                                         {{0.2, -0.05, 0.6}, 0.03},
                                                         {{0.03, -0.02, 0.15}, 0.012},
                                                         {{0.3, 0.1, 0.9}, 0.04}}) {
        frame.instances.push_back(
            At(testing::SphereAsset(r, 32, 48, id), p, id, scene::Category::kFruit));
        ++id;
    }
    frame.instances[4].asset = Recolored(frame.instances[4].asset, {0.0005f, 0.0004f, 0.0004f}, 50);
    frame.instances[5].asset = Recolored(frame.instances[5].asset, {1.0f, 1.0f, 1.0f}, 51);
    const StereoDepthResult out = pipe.Run(frame, Defaults(), 2024);
    const cv::Mat& ideal = pipe.left.depth_m;
    const int w = ideal.cols, h = ideal.rows;
    cv::Mat side(h, 4 * w, CV_8UC3);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            side.at<cv::Vec3b>(y, x) = DepthColor(ideal.at<float>(y, x), 0.1f, 1.3f);
            side.at<cv::Vec3b>(y, w + x) = DepthColor(out.depth_m.at<float>(y, x), 0.1f, 1.3f);
            side.at<cv::Vec3b>(y, 2 * w + x) = ReasonColor(out.reason.at<uint8_t>(y, x));
            side.at<cv::Vec3b>(y, 3 * w + x) = pipe.left.color_bgr.at<cv::Vec3b>(y, x);
        }
    }
    testing::WritePpm(std::filesystem::path(dir) / "stereo_depth_ideal_model_reasons_color.ppm", side);
    // A close-up of the noise: the modelled minus the ideal depth on the flat wall at 1 m, ±10 mm.
    const StereoDepthResult wall = pipe.Run(WallFrame(1.0), Defaults(), 7);
    cv::Mat noise(h, w, CV_8UC3);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const float m = wall.depth_m.at<float>(y, x);
            noise.at<cv::Vec3b>(y, x) =
                m > 0 ? DepthColor(1.0f + (m - pipe.left.depth_m.at<float>(y, x)), 0.99f, 1.01f)
                      : cv::Vec3b(0, 0, 0);
        }
    }
    testing::WritePpm(std::filesystem::path(dir) / "stereo_depth_wall_1m_noise_pm10mm.ppm", noise);
}

}  // namespace
}  // namespace berrysynth::renderer
