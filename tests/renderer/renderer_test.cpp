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

}  // namespace
}  // namespace berrysynth::renderer
