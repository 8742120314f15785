// Active stereo (renderer/active_stereo.h) against what is published about real D4xx units
// (label slow, tests/CMakeLists.txt): each test renders through the real renderer (Embree casts,
// the IR pair, StereoSGBM) and prints its figures.
#include "renderer/active_stereo.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "renderer/renderer.h"
#include "scene/camera_presets.h"
#include "tests/renderer/test_scenes.h"

namespace berrysynth::renderer {
namespace {

// The D435's depth stream at 848x480, its SDK default (f ≈ 433 px, B = 50 mm).
const scene::RealSensePreset& D435() {
    static const scene::RealSensePreset p = *scene::FindRealSensePreset("d435", 848, 480);
    return p;
}

std::shared_ptr<const scene::Asset> MeshAsset(scene::Mesh mesh, uint32_t id, const Eigen::Vector3f& rgb) {
    scene::Asset a;
    a.id = id;
    a.name = "test:mesh";
    mesh.colors.assign(mesh.positions.size(), rgb);
    scene::ComputeVertexNormals(mesh);
    a.mesh = std::move(mesh);
    return std::make_shared<const scene::Asset>(std::move(a));
}

// An axis-aligned box centred on the object origin (a wall is a thin one), with an asset id of
// its own: the renderer caches meshes and BVHs by asset id.
std::shared_ptr<const scene::Asset> BoxAsset(const Eigen::Vector3f& size_m, float grey) {
    static uint32_t next_id = 1;
    const uint32_t id = next_id++;
    scene::Mesh m;
    const Eigen::Vector3f h = size_m / 2;
    for (int c = 0; c < 8; ++c) m.positions.push_back({c & 1 ? h.x() : -h.x(), c & 2 ? h.y() : -h.y(), c & 4 ? h.z() : -h.z()});
    m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    // Flat faces: each triangle its own corners, so that the vertex normals are the faces'.
    scene::Mesh flat;
    for (const Eigen::Vector3i& t : m.triangles) {
        const int base = static_cast<int>(flat.positions.size());
        for (int k = 0; k < 3; ++k) flat.positions.push_back(m.positions[t[k]]);
        flat.triangles.push_back({base, base + 1, base + 2});
    }
    return MeshAsset(std::move(flat), id, {grey, grey, grey});
}

scene::Instance At(std::shared_ptr<const scene::Asset> asset, const Eigen::Vector3d& p, uint16_t id) {
    scene::Instance inst;
    inst.asset = std::move(asset);
    inst.world_from_object.translation() = p;
    inst.instance_id = id;
    inst.category = scene::Category::kOther;  // IR reflectance from its grey
    return inst;
}

// The colour camera at the origin looking along +z, depth measured by active stereo on the
// depth stream's own grid, lit by the projector alone (indoors, no light, no ambient): the
// wall has no texture but the dots.
scene::FrameDescription DarkRoom() {
    scene::FrameDescription frame = testing::AxisFrame(D435().color.width, D435().color.height, D435().color.fx);
    frame.camera = D435().color;
    frame.seed = 5;
    frame.lights.clear();
    frame.ambient_sky = frame.ambient_ground = {0, 0, 0};
    frame.stereo_depth = scene::FrameDescription::StereoDepth{D435().camera, D435().depth, scene::DepthAlignment::kDepth};
    frame.stereo_depth->active = true;
    return frame;
}

void AddWall(scene::FrameDescription& frame, double z, float grey = 0.5f) {
    frame.instances.push_back(At(BoxAsset({float(4 * z), float(3 * z), 0.01f}, grey), {0, 0, z + 0.005}, 1));
}

// The depth imager's ideal depth: the same frame cast from its pose, no stereo model.
cv::Mat IdealDepth(Renderer& renderer, const scene::FrameDescription& frame) {
    scene::FrameDescription ideal = frame;
    ideal.camera = frame.stereo_depth->stream;
    ideal.world_from_camera = frame.world_from_camera * frame.stereo_depth->camera.ColorFromDepth();
    ideal.stereo_depth.reset();
    return renderer.Render(ideal).depth_m;
}

struct Fill {
    double rms_m = 0;        // measured minus ideal
    double plane_rms_m = 0;  // measured minus the plane fitted to it (Intel's spatial noise)
    double fill = 0;         // measured over pixels with ideal depth
    int64_t valid = 0;
};

// Over `roi` of the depth stream: the RMS of measured minus ideal depth where both exist, the
// RMS about the least-squares plane z = a + b u + c v through the measured depth (what Intel's
// depth quality tool reports for a wall), and the fraction of pixels with ideal depth that
// were measured.
Fill Measure(const cv::Mat& measured, const cv::Mat& ideal, const cv::Rect& roi) {
    double sum2 = 0;
    int64_t n = 0, surface = 0;
    std::vector<float> a, b;
    for (int y = roi.y; y < roi.y + roi.height; ++y) {
        for (int x = roi.x; x < roi.x + roi.width; ++x) {
            const float z = ideal.at<float>(y, x), m = measured.at<float>(y, x);
            if (!(z > 0)) continue;
            ++surface;
            if (!(m > 0)) continue;
            sum2 += (m - z) * (m - z);
            ++n;
            a.insert(a.end(), {1.0f, float(x), float(y)});
            b.push_back(m);
        }
    }
    Fill f{n ? std::sqrt(sum2 / n) : 0.0, 0, surface ? double(n) / surface : 0.0, n};
    if (n >= 3) {
        const cv::Mat A(int(n), 3, CV_32F, a.data()), B(int(n), 1, CV_32F, b.data());
        cv::Mat coeffs;
        cv::solve(A, B, coeffs, cv::DECOMP_SVD);
        f.plane_rms_m = cv::norm(A * coeffs - B) / std::sqrt(double(n));
    }
    return f;
}

// The central quarter of the view (Intel characterises over the central 10-20 % of the field).
cv::Rect Centre(const cv::Mat& m) { return {m.cols * 3 / 8, m.rows * 3 / 8, m.cols / 4, m.rows / 4}; }

// Intel's RMS error for a well-textured flat target (tuning white paper): Z² · s / (f · B),
// subpixel s = 0.08.
double IntelRmsM(double z) { return z * z * 0.08 / (D435().depth.fx * D435().camera.baseline_m); }

TEST(ActiveStereoTest, TexturelessWallRmsAgainstIntelsFormulaAndFill) {
    Renderer renderer(2);
    std::vector<double> ratios;
    for (const double z : {0.3, 0.5, 1.0, 1.5, 2.0}) {
        scene::FrameDescription frame = DarkRoom();
        AddWall(frame, z);
        const cv::Mat measured = renderer.Render(frame).depth_m;
        const cv::Mat ideal = IdealDepth(renderer, frame);
        const Fill centre = Measure(measured, ideal, Centre(measured));
        const Fill whole = Measure(measured, ideal, {0, 0, measured.cols, measured.rows});
        const double ratio = centre.plane_rms_m / IntelRmsM(z);
        std::printf("wall at %.1f m: RMS about the fitted plane %.3f mm, Intel Z^2 s/(f B) %.3f mm (ratio %.2f); "
                    "against ideal depth %.3f mm (bias included); fill %.1f %% centre, %.1f %% whole view\n",
                    z, centre.plane_rms_m * 1e3, IntelRmsM(z) * 1e3, ratio, centre.rms_m * 1e3, 100 * centre.fill,
                    100 * whole.fill);
        // The target: Intel's figure within 30 %. Measured 2026-12-21 the ratio is 1.05,
        // 0.98, 1.05, 0.91, 0.99 at these distances with the default speckle_contrast 0.2, the
        // one figure chosen on this test (0, 0.2, 0.4 and 0.6 gave ratios near 0.4, 1.0, 2.0 and
        // 3.0 at every distance). Without speckle the matcher is some 2.5 times more precise
        // than a D4 (0.41, 0.46, 0.42, 0.38, 0.35), and not for want of shot or read noise (none
        // at all: 0.34-0.45); before MatchIrPair refined SGBM's pixel-locked disparity the
        // ratios followed the wall's disparity fraction (0.59, 1.76, 2.66, 3.40, 0.47 for
        // fractions 0.17, 0.30, 0.65, 0.43, 0.83). What the test checks beyond the calibration is
        // that one contrast gives Intel's Z^2 growth over the whole range.
        EXPECT_GT(ratio, 0.7) << z << " m";
        EXPECT_LT(ratio, 1.3) << z << " m";
        EXPECT_GT(centre.fill, 0.9) << z << " m";
        ratios.push_back(ratio);
    }
    // No pixel locking: the ratio varies by less than 1.6 times over the five distances (it
    // varied 7 times with SGBM's fit alone).
    EXPECT_LT(*std::max_element(ratios.begin(), ratios.end()) / *std::min_element(ratios.begin(), ratios.end()), 1.6);
}

// The same frame and seed give the same bytes; another pattern seed moves the dots.
TEST(ActiveStereoTest, DeterministicPerSeedAndPatternSeed) {
    Renderer renderer(2);
    scene::FrameDescription frame = DarkRoom();
    frame.stereo_depth->ir_images = true;
    AddWall(frame, 0.8);
    const RenderedFrame a = renderer.Render(frame), b = renderer.Render(frame);
    EXPECT_EQ(cv::norm(a.depth_m, b.depth_m, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(a.ir_left, b.ir_left, cv::NORM_INF), 0);
    frame.stereo_depth->model.pattern_seed = 3;
    const RenderedFrame c = renderer.Render(frame);
    EXPECT_GT(cv::norm(a.ir_left, c.ir_left, cv::NORM_L1), 0);
    // Without output.ir_images the pair is not kept.
    frame.stereo_depth->ir_images = false;
    EXPECT_TRUE(renderer.Render(frame).ir_left.empty());
}

// The dots fall off as 1/r² from the emitter: two walls side by side, at 0.5 and 1.0 m, in one
// image (one exposure); the dots' peaks (the 99th percentile) differ fourfold.
TEST(ActiveStereoTest, DotsFallOffWithDistance) {
    Renderer renderer(2);
    scene::FrameDescription frame = DarkRoom();
    frame.stereo_depth->ir_images = true;
    frame.stereo_depth->model.ir_exposure = 0.8;  // below the auto exposure: no dot clips
    frame.stereo_depth->model.ir_full_well_e = 0;  // no noise
    frame.instances.push_back(At(BoxAsset({1.0f, 2.0f, 0.01f}, 0.5f), {-0.5, 0, 0.5}, 1));
    frame.instances.push_back(At(BoxAsset({2.0f, 4.0f, 0.01f}, 0.5f), {1.0, 0, 1.0}, 2));
    const cv::Mat ir = renderer.Render(frame).ir_left;
    const auto peak = [&](const cv::Rect& r) {
        const cv::Mat roi = ir(r).clone();
        std::vector<uint8_t> v(roi.begin<uint8_t>(), roi.end<uint8_t>());
        std::nth_element(v.begin(), v.begin() + v.size() * 99 / 100, v.end());
        return double(v[v.size() * 99 / 100]);
    };
    const double near = peak({ir.cols / 8, ir.rows / 4, ir.cols / 4, ir.rows / 2});
    const double far = peak({ir.cols * 5 / 8, ir.rows / 4, ir.cols / 4, ir.rows / 2});
    std::printf("dot peaks: wall at 0.5 m %.0f DN, at 1.0 m %.0f DN (ratio %.2f, 1/r^2: 4)\n", near, far, near / far);
    EXPECT_LT(near, 255);
    EXPECT_NEAR(near / far, 4.0, 1.0);
}

// A box at 0.4 m before a wall at 1 m: the emitter (25 mm right of the left imager) leaves a
// band of wall without dots beside the box's left edge, f·Δx·(1/0.4 - 1/1) ≈ 16 px wide.
TEST(ActiveStereoTest, ProjectorShadowBesideTheBox) {
    Renderer renderer(2);
    scene::FrameDescription frame = DarkRoom();
    frame.stereo_depth->ir_images = true;
    AddWall(frame, 1.0);
    frame.instances.push_back(At(BoxAsset({0.2f, 0.2f, 0.02f}, 0.5f), {0.1, 0, 0.4}, 2));
    const RenderedFrame out = renderer.Render(frame);
    const cv::Mat ideal = IdealDepth(renderer, frame);
    const int y = ideal.rows / 2;
    int edge = 0;
    while (edge < ideal.cols && !(ideal.at<float>(y, edge) > 0 && ideal.at<float>(y, edge) < 0.5)) ++edge;
    const double predicted = D435().depth.fx * 0.025 * (1 / 0.4 - 1 / 1.0);
    const auto band_mean = [&](int x0, int x1) { return cv::mean(out.ir_left(cv::Rect(x0, y - 20, x1 - x0, 40)))[0]; };
    const double shadow = band_mean(edge - int(predicted) + 3, edge - 1), lit = band_mean(edge - 80, edge - 40);
    std::printf("projector shadow: box edge at x = %d, predicted %.1f px wide; IR mean %.1f DN in it, %.1f DN on the "
                "lit wall\n",
                edge, predicted, shadow, lit);
    EXPECT_LT(shadow, 0.2 * lit);
}

// Edge fattening: the box's depth spills onto the wall beside it by about half the matching
// window, as block matchers do.
TEST(ActiveStereoTest, BoxEdgeFattensByAboutHalfTheWindow) {
    Renderer renderer(2);
    scene::FrameDescription frame = DarkRoom();
    AddWall(frame, 1.0);
    frame.instances.push_back(At(BoxAsset({0.2f, 0.2f, 0.02f}, 0.5f), {0.0, 0, 0.5}, 2));
    const cv::Mat measured = renderer.Render(frame).depth_m;
    const cv::Mat ideal = IdealDepth(renderer, frame);
    std::vector<double> widths;
    for (int y = ideal.rows / 2 - 30; y < ideal.rows / 2 + 30; ++y) {
        // The box's right edge (no occlusion shadow on that side): pixels right of it whose
        // ideal depth is the wall's but whose measured depth is the box's.
        int last = -1;
        for (int x = 0; x < ideal.cols; ++x) {
            if (ideal.at<float>(y, x) > 0 && ideal.at<float>(y, x) < 0.7) last = x;
        }
        if (last < 0) continue;
        int spill = 0;
        while (last + 1 + spill < ideal.cols) {
            const float m = measured.at<float>(y, last + 1 + spill);
            if (!(m > 0 && m < 0.7)) break;
            ++spill;
        }
        widths.push_back(spill);
    }
    ASSERT_FALSE(widths.empty());
    std::nth_element(widths.begin(), widths.begin() + widths.size() / 2, widths.end());
    const double median = widths[widths.size() / 2];
    const double window = frame.stereo_depth->model.block_size_px;
    std::printf("edge fattening at the box's right edge: median %.0f px (window %.0f px, half %.1f)\n", median, window,
                window / 2);
    EXPECT_GE(median, 1);
    EXPECT_LE(median, window);
}

// Holes: a stalk below the matchable width loses its depth where a wider one keeps it; the
// fill of dark and specular surfaces is printed beside a matte one's.
TEST(ActiveStereoTest, HolesOnThinStalksDarkAndSpecularSurfaces) {
    Renderer renderer(2);
    const auto fill_of = [&](scene::FrameDescription frame, uint16_t id, double max_z) {
        const RenderedFrame out = renderer.Render(frame);
        scene::FrameDescription ideal_frame = frame;
        ideal_frame.camera = frame.stereo_depth->stream;
        ideal_frame.world_from_camera = frame.world_from_camera * frame.stereo_depth->camera.ColorFromDepth();
        ideal_frame.stereo_depth.reset();
        const RenderedFrame ideal = renderer.Render(ideal_frame);
        int64_t on = 0, measured = 0;
        for (int y = 0; y < ideal.instance_ids.rows; ++y) {
            for (int x = 0; x < ideal.instance_ids.cols; ++x) {
                if (ideal.instance_ids.at<uint16_t>(y, x) != id) continue;
                ++on;
                const float m = out.depth_m.at<float>(y, x);
                if (m > 0 && m < max_z && std::abs(m - ideal.depth_m.at<float>(y, x)) < 0.02) ++measured;
            }
        }
        return on ? double(measured) / on : 0.0;
    };
    // Stalks 2 mm (about 1.4 px at 0.6 m) and 15 mm thick before a wall at 1 m.
    const auto stalk = [&](float width_m) {
        scene::FrameDescription frame = DarkRoom();
        AddWall(frame, 1.0);
        frame.instances.push_back(At(BoxAsset({width_m, 0.3f, width_m}, 0.5f), {0.0, 0, 0.6}, 2));
        return fill_of(frame, 2, 0.8);
    };
    const double thin = stalk(0.002), thick = stalk(0.015);
    // Walls at 0.6 m: grey 0.5 matte, grey and glossy (a wet berry's skin), and a dark one
    // beside a grey one (the auto exposure brightens a frame that is dark all over).
    const auto wall = [&](float grey, float roughness, float specular, bool beside_grey) {
        scene::FrameDescription frame = DarkRoom();
        frame.instances.push_back(At(BoxAsset({2.0f, 2.0f, 0.01f}, grey), {beside_grey ? -1.0 : 0.0, 0, 0.6}, 1));
        frame.instances[0].material.roughness = roughness;
        frame.instances[0].material.specular = specular;
        if (beside_grey) frame.instances.push_back(At(BoxAsset({2.0f, 2.0f, 0.01f}, 0.5f), {1.0, 0, 0.6}, 3));
        return fill_of(frame, 1, 1.0);
    };
    const double matte = wall(0.5f, 0.8f, 0.04f, true), dark = wall(0.03f, 0.8f, 0.04f, true);
    const double glossy_matte = wall(0.5f, 0.8f, 0.04f, false), glossy = wall(0.5f, 0.3f, 0.3f, false);
    std::printf("fill: stalk 2 mm %.1f %%, 15 mm %.1f %%; half wall grey %.1f %%, dark %.1f %%; whole wall matte "
                "%.1f %%, glossy %.1f %%\n",
                100 * thin, 100 * thick, 100 * matte, 100 * dark, 100 * glossy_matte, 100 * glossy);
    EXPECT_LT(thin, 0.3);
    EXPECT_GT(thick, 0.5);
    // Measured 2026-12-21: dark 71.6 % beside grey 84.8 %; glossy 88.8 % against matte 89.3 %:
    // a GGX highlight of roughness 0.3 does not clip the pattern away, so the specular holes
    // of real units are NOT reproduced; only that the glossy surface loses no more than the
    // matte one is pinned.
    EXPECT_LT(dark, matte - 0.05);
    EXPECT_LE(glossy, glossy_matte + 0.01);
}

}  // namespace
}  // namespace berrysynth::renderer
