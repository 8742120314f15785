#include "renderer/renderer.h"

#include <gtest/gtest.h>

#include "scene/rng.h"
#include "tests/renderer/test_scenes.h"

namespace berrysynth::renderer {
namespace {

using testing::AxisFrame;
using testing::SphereAsset;

scene::Instance At(std::shared_ptr<const scene::Asset> asset, const Eigen::Vector3d& p, uint16_t id,
                   const Eigen::Matrix3d& r = Eigen::Matrix3d::Identity()) {
    scene::Instance inst;
    inst.asset = std::move(asset);
    inst.world_from_object.linear() = r;
    inst.world_from_object.translation() = p;
    inst.instance_id = id;
    return inst;
}

// Pixels where both passes cover, where they agree on depth, and where coverage agrees.
struct Agreement {
    double depth_fraction = 0, coverage_fraction = 0;
    int64_t both = 0;
};

Agreement Compare(const RenderedFrame& f) {
    Agreement a;
    int64_t depth_ok = 0, coverage_ok = 0;
    for (int y = 0; y < f.depth_m.rows; ++y) {
        for (int x = 0; x < f.depth_m.cols; ++x) {
            const float raster = f.raster_depth_m.at<float>(y, x), ray = f.depth_m.at<float>(y, x);
            coverage_ok += (raster > 0) == (f.instance_ids.at<uint16_t>(y, x) > 0);
            if (raster > 0 && ray > 0) {
                ++a.both;
                depth_ok += std::abs(raster - ray) <= 0.001f;
            }
        }
    }
    a.depth_fraction = a.both ? static_cast<double>(depth_ok) / a.both : 0;
    a.coverage_fraction = static_cast<double>(coverage_ok) / f.depth_m.total();
    return a;
}

TEST(RendererTest, SphereOnAxisGivesDepthDMinusRAtTheCentrePixel) {
    Renderer renderer(2);
    for (const double d : {0.3, 0.55, 1.2}) {
        const double r = 0.02;
        scene::FrameDescription frame = AxisFrame();
        frame.instances.push_back(At(SphereAsset(r, 64, 96, 1), {0, 0, d}, 7));
        const RenderedFrame out = renderer.Render(frame);
        const int cx = 160, cy = 120;
        EXPECT_NEAR(out.depth_m.at<float>(cy, cx), d - r, 1e-4) << "ray-cast depth at d = " << d;
        EXPECT_NEAR(out.raster_depth_m.at<float>(cy, cx), d - r, 1e-4) << "raster depth at d = " << d;
        EXPECT_EQ(out.instance_ids.at<uint16_t>(cy, cx), 7);
        EXPECT_EQ(out.instance_ids.at<uint16_t>(0, 0), 0);
        EXPECT_EQ(out.depth_m.at<float>(0, 0), 0.0f);
        // The silhouette's radius in pixels is f r / sqrt(d^2 - r^2).
        const double radius_px = 300 * r / std::sqrt(d * d - r * r);
        const int64_t expected = static_cast<int64_t>(std::numbers::pi * radius_px * radius_px);
        ASSERT_EQ(out.silhouettes.size(), 1u);
        EXPECT_NEAR(out.silhouettes[0].pixel_count, expected, 0.05 * expected + 8);
    }
}

TEST(RendererTest, RasterAndRayCastAgree) {
    Renderer renderer(2);
    scene::FrameDescription frame = AxisFrame(640, 480, 600);
    frame.camera.cx = 319.5;
    frame.camera.cy = 239.5;
    scene::Rng rng(3);
    uint16_t id = 1;
    for (int i = 0; i < 25; ++i) {
        const Eigen::Vector3d p(rng.Uniform(-0.15, 0.15), rng.Uniform(-0.1, 0.1), rng.Uniform(0.35, 0.7));
        const Eigen::Matrix3d r = Eigen::AngleAxisd(rng.Uniform(0, 6.3), Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized()).toRotationMatrix();
        frame.instances.push_back(At(SphereAsset(rng.Uniform(0.01, 0.03), 12, 16, id), p, id, r));
        ++id;
    }
    const RenderedFrame out = renderer.Render(frame);
    const Agreement a = Compare(out);
    EXPECT_GT(a.both, 20000);
    EXPECT_GE(a.depth_fraction, 0.999);
    EXPECT_GE(a.coverage_fraction, 0.999);
}

TEST(RendererTest, ColourIsLitAndBackgroundIsSky) {
    Renderer renderer(1);
    scene::FrameDescription frame = AxisFrame();
    frame.instances.push_back(At(SphereAsset(0.03, 32, 48, 1), {0, 0, 0.4}, 1));
    const RenderedFrame out = renderer.Render(frame);
    const cv::Scalar berry = cv::mean(out.color_bgr, out.instance_ids == 1);
    const cv::Vec3b corner = out.color_bgr.at<cv::Vec3b>(0, 0);
    EXPECT_GT(berry[2], 2 * berry[1]);  // a red berry (with a white highlight): R well above G
    EXPECT_GT(corner[0], corner[2]);      // blue-ish sky: B above R
}

// A square facing the camera (normal -Z) at z = 0 in its own frame, as a ground-category
// instance: it receives shadows and casts none.
std::shared_ptr<const scene::Asset> Wall(double half_size_m, uint32_t id) {
    scene::Asset a;
    a.id = id;
    a.name = "test:wall";
    const float h = static_cast<float>(half_size_m);
    a.mesh.positions = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
    a.mesh.normals.assign(4, Eigen::Vector3f(0, 0, -1));
    a.mesh.colors.assign(4, Eigen::Vector3f(0.5f, 0.5f, 0.5f));
    a.mesh.triangles = {{0, 2, 1}, {0, 3, 2}};
    return std::make_shared<const scene::Asset>(std::move(a));
}

// A ball between the light and a wall at z = 0.5 darkens the wall where the ray from the light
// through the ball's centre meets it (directional: along the light; point: from its position),
// and nowhere else; `shadows: false` and the ray cast's depth and ids are unaffected.
TEST(RendererTest, LightsCastShadowsWhereTheGeometrySays) {
    Renderer renderer(2);
    const double f = 300, wall_z = 0.5, cx = 160, cy = 120;
    const Eigen::Vector3d ball(0, 0, 0.35);
    const auto pixel_x = [&](double x_m) { return static_cast<int>(std::lround(cx + f * x_m / wall_z)); };
    scene::Light directional;
    directional.direction_world = Eigen::Vector3d(0.6, 0, 1).normalized();
    directional.radiance = {2, 2, 2};
    scene::Light point;
    point.directional = false;
    point.position_world = {-0.2, 0, 0.05};
    point.radiance = {0.6f, 0.6f, 0.6f};
    // Where the ray through the ball's centre meets the wall.
    const double directional_x = ball.x() + (wall_z - ball.z()) * 0.6;
    const double point_x = point.position_world.x() + (ball - point.position_world).x() * (wall_z - point.position_world.z()) / (ball - point.position_world).z();
    for (const auto& [light, shadow_x] : {std::pair{directional, directional_x}, std::pair{point, point_x}}) {
        scene::FrameDescription frame = AxisFrame();
        frame.lights = {light};
        frame.instances.push_back(At(SphereAsset(0.03, 32, 48, 1), ball, 1));
        scene::Instance wall = At(Wall(0.5, 2), {0, 0, wall_z}, 2);
        wall.category = scene::Category::kGround;
        frame.instances.push_back(wall);
        const RenderedFrame lit = renderer.Render(frame);
        frame.lights[0].shadows = false;
        const RenderedFrame unshadowed = renderer.Render(frame);
        const int sx = pixel_x(shadow_x), sy = static_cast<int>(cy);
        ASSERT_GT(sx, 200) << "the shadow must fall clear of the ball's own image";
        ASSERT_EQ(lit.instance_ids.at<uint16_t>(sy, sx), 2);
        const auto grey = [](const RenderedFrame& r, int x, int y) { return r.color_bgr.at<cv::Vec3b>(y, x)[1]; };
        EXPECT_LT(grey(lit, sx, sy), 0.6 * grey(unshadowed, sx, sy)) << "the wall behind the ball is in shadow at x = " << sx;
        // Beside the shadow (above it, and mirrored about the ball) the wall is lit as without shadows.
        for (const auto [x, y] : {std::pair{sx, sy - 50}, std::pair{static_cast<int>(2 * cx) - sx, sy}}) {
            EXPECT_NEAR(grey(lit, x, y), grey(unshadowed, x, y), 1) << "lit wall at " << x << ", " << y;
        }
        EXPECT_EQ(cv::norm(lit.depth_m, unshadowed.depth_m, cv::NORM_INF), 0);
        EXPECT_EQ(cv::norm(lit.raster_depth_m, unshadowed.raster_depth_m, cv::NORM_INF), 0);
        // The ball's lit side does not shadow itself (no acne): it matches the unshadowed render.
        const cv::Mat ball_mask = lit.instance_ids == 1;
        EXPECT_NEAR(cv::mean(lit.color_bgr, ball_mask)[1], cv::mean(unshadowed.color_bgr, ball_mask)[1], 1.0);
    }
}

}  // namespace
}  // namespace berrysynth::renderer
