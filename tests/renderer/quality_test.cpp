// The colour image's quality settings (scene::RenderQuality) and defocus: anti-aliasing blends
// silhouette pixels while the labels stay the ray cast's; ambient occlusion darkens what is
// covered and leaves the open alone, its cheap estimate near the many-ray reference; defocus
// blurs what is out of focus and keeps what is in focus sharp.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <string>
#include <utility>

#include "renderer/renderer.h"
#include "scene/color.h"
#include "tests/renderer/test_scenes.h"

namespace berrysynth::renderer {
namespace {

using testing::AxisFrame;
using testing::SphereAsset;
using testing::SquareAsset;

scene::Instance At(std::shared_ptr<const scene::Asset> asset, const Eigen::Vector3d& p, uint16_t id,
                   scene::Category category = scene::Category::kOther) {
    scene::Instance inst;
    inst.asset = std::move(asset);
    inst.world_from_object.translation() = p;
    inst.instance_id = id;
    inst.category = category;
    return inst;
}

// `frame` on a black sky, lit by a uniform ambient term of `ambient` alone.
scene::FrameDescription AmbientOnly(scene::FrameDescription frame, float ambient) {
    frame.background = {0, 0, 0};
    frame.ambient_sky = frame.ambient_ground = {ambient, ambient, ambient};
    frame.lights.clear();
    return frame;
}

// A white square whose left edge runs through the middle of a pixel column, on a black sky,
// lit only by a uniform ambient term.
scene::FrameDescription EdgeFrame() {
    scene::FrameDescription frame = AmbientOnly(AxisFrame(81, 61, 100), 1);
    // At z = 1 a pixel is 1 cm; the square's left edge at x = 0.06 m runs through pixel 46's centre.
    frame.instances.push_back(At(SquareAsset(0.25, 1, 1.0f), {0.31, 0, 1}, 1));
    return frame;
}

TEST(QualityTest, AntialiasingBlendsTheSilhouetteAndLeavesTheLabelsAsTheRayCastSees) {
    Renderer renderer(2);
    scene::FrameDescription frame = EdgeFrame();
    const RenderedFrame hard = renderer.Render(frame);
    const int row = 30;
    // Without anti-aliasing every pixel is sky or square.
    for (int x = 0; x < 81; ++x) {
        const int v = hard.color_bgr.at<cv::Vec3b>(row, x)[1];
        EXPECT_TRUE(v == 0 || v == 255) << x << ": " << v;
    }
    // The shaded colour in 8-bit sRGB, and in linear float where a colour sensor acts on the
    // light (a vignetting too small to change a value).
    scene::ColorSensor linear_sensor;
    linear_sensor.vignetting = 1e-6f;
    for (const auto& [antialias, linear] : {std::pair(2, false), std::pair(3, false), std::pair(4, false), std::pair(2, true)}) {
        frame.quality.antialias = antialias;
        if (linear) frame.color_sensor = linear_sensor;
        const std::string what = std::to_string(antialias) + (linear ? ", linear" : "");
        const RenderedFrame soft = renderer.Render(frame);
        EXPECT_EQ(cv::norm(soft.instance_ids != hard.instance_ids, cv::NORM_L1), 0) << what;
        EXPECT_EQ(cv::norm(soft.depth_m, hard.depth_m, cv::NORM_INF), 0) << what;
        EXPECT_EQ(cv::norm(soft.raster_depth_m, hard.raster_depth_m, cv::NORM_INF), 0) << what;
        // Inside and outside the square as before; the column the edge halves is grey, about
        // half the light (in linear light: sRGB 188 is 0.5).
        EXPECT_EQ(soft.color_bgr.at<cv::Vec3b>(row, 40)[1], 0) << what;
        EXPECT_EQ(soft.color_bgr.at<cv::Vec3b>(row, 60)[1], 255) << what;
        const int edge = soft.color_bgr.at<cv::Vec3b>(row, 46)[1];
        const double covered = scene::SrgbToLinear(static_cast<float>(edge) / 255.0f);
        EXPECT_NEAR(covered, 0.5, 0.26) << what << ": edge pixel " << edge;
        int partial = 0;
        for (int x = 0; x < 81; ++x) {
            const int v = soft.color_bgr.at<cv::Vec3b>(row, x)[1];
            partial += v > 0 && v < 255;
        }
        EXPECT_EQ(partial, 1) << what << ": one column straddles the vertical edge";
    }
}

// The linear-light mean of each k x k block of an sRGB image: what a pixel of a camera with k
// times fewer pixels along each side integrates.
cv::Mat BoxDownsampleLinear(const cv::Mat& bgr, int k) {
    cv::Mat linear(bgr.size(), CV_32FC3);
    for (int y = 0; y < bgr.rows; ++y) {
        for (int x = 0; x < bgr.cols; ++x) {
            for (int c = 0; c < 3; ++c) linear.at<cv::Vec3f>(y, x)[c] = scene::SrgbToLinear(bgr.at<cv::Vec3b>(y, x)[c] / 255.0f);
        }
    }
    cv::Mat small;
    cv::resize(linear, small, cv::Size(bgr.cols / k, bgr.rows / k), 0, 0, cv::INTER_AREA);
    return small;
}

// A lit ball in front of a tilted square on the sky, against the same frame rendered with 4x4
// times the pixels and box-filtered in linear light (a camera's pixels integrate): on the pixels
// where the two differ most, the silhouettes, anti-aliasing brings the image most of the way to
// the reference.
TEST(QualityTest, AntialiasingApproachesTheSupersampledImageAtTheEdges) {
    Renderer renderer(2);
    scene::FrameDescription frame = AxisFrame(81, 61, 100);
    frame.background = {0.2f, 0.3f, 0.6f};
    scene::Instance square = At(SquareAsset(0.12, 2, 0.9f), {0.04, 0.02, 0.8}, 2);
    square.world_from_object.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
    frame.instances.push_back(square);
    frame.instances.push_back(At(SphereAsset(0.06, 24, 32, 1), {-0.05, 0.0, 0.6}, 1));
    scene::FrameDescription fine = frame;
    constexpr int kScale = 4;
    fine.camera.width *= kScale, fine.camera.height *= kScale;
    fine.camera.fx *= kScale, fine.camera.fy *= kScale;
    // Pixel (u, v)'s centre is fine pixel (4 u + 1.5, 4 v + 1.5).
    fine.camera.cx = kScale * frame.camera.cx + 1.5, fine.camera.cy = kScale * frame.camera.cy + 1.5;
    const cv::Mat reference = BoxDownsampleLinear(renderer.Render(fine).color_bgr, kScale);
    const auto error = [&](int antialias) {
        frame.quality.antialias = antialias;
        const RenderedFrame r = renderer.Render(frame);
        cv::Mat difference;
        cv::absdiff(BoxDownsampleLinear(r.color_bgr, 1), reference, difference);
        cv::Mat per_pixel;
        cv::transform(difference, per_pixel, cv::Matx13f(1, 1, 1));
        return per_pixel;
    };
    const cv::Mat one = error(1), two = error(2), four = error(4);
    const cv::Mat edges = one > 0.05f;  // silhouette pixels: the summed channels off by 5 % of white
    const int count = cv::countNonZero(edges);
    ASSERT_GT(count, 100);
    const double e1 = cv::mean(one, edges)[0], e2 = cv::mean(two, edges)[0], e4 = cv::mean(four, edges)[0];
    std::printf("mean |image - 4x4 supersampled| on %d edge pixels, linear RGB summed: antialias 1 %.3f, 2 %.3f, 4 %.3f\n",
                count, e1, e2, e4);
    EXPECT_LT(e2, 0.5 * e1);
    EXPECT_LT(e4, 0.3 * e1);
    // Away from the edges the images agree as closely as the one-ray image does.
    EXPECT_LT(cv::mean(four, ~edges)[0], cv::mean(one, ~edges)[0] + 0.002);
}

// A berry-sized ball 2 cm above a floor, lit by ambient light alone: with ambient occlusion the
// floor under the ball darkens and the floor far from it does not; the ball's cheap estimate
// (4 rays, or 1, and the filter) lies near 64 unfiltered rays'.
TEST(QualityTest, AmbientOcclusionDarkensTheCoveredFloorAndNotTheOpen) {
    Renderer renderer(2);
    scene::FrameDescription frame = AmbientOnly(AxisFrame(161, 121, 150), 0.6f);
    // The camera looks along +Z at a floor facing it at z = 0.5 (the floor's "up" is -Z), a ball
    // of radius 3 cm 2 cm in front of it, seen off its centre so that the floor beside it shows.
    frame.instances.push_back(At(SquareAsset(0.5, 2, 0.5f), {0, 0, 0.5}, 2, scene::Category::kGround));
    frame.instances.push_back(At(SphereAsset(0.03, 24, 32, 1), {0.06, 0, 0.45}, 1));
    const RenderedFrame open = renderer.Render(frame);
    frame.quality.occlusion_rays = 4;
    const RenderedFrame cheap = renderer.Render(frame);
    frame.quality.occlusion_rays = 1;
    const RenderedFrame cheapest = renderer.Render(frame);
    frame.quality.occlusion_rays = 64;
    const RenderedFrame reference = renderer.Render(frame);
    const auto grey = [](const RenderedFrame& r, int x, int y) { return static_cast<int>(r.color_bgr.at<cv::Vec3b>(y, x)[1]); };
    // The floor just beside the ball's silhouette (x 90-110), and far from it.
    const int near_x = 88, far_x = 5, y = 60;
    ASSERT_EQ(open.instance_ids.at<uint16_t>(y, near_x), 2);
    EXPECT_LT(grey(cheap, near_x, y), grey(open, near_x, y) - 5) << "the floor beside the ball";
    EXPECT_NEAR(grey(cheap, far_x, y), grey(open, far_x, y), 1) << "the open floor";
    EXPECT_LE(grey(reference, near_x, y), grey(open, near_x, y) - 5);
    // The cheap estimates against the reference, over the whole image and where it darkens.
    const cv::Mat darkened = cv::abs(reference.color_bgr - open.color_bgr) > 0;
    const auto error = [&](const RenderedFrame& r, const cv::Mat& where) {
        cv::Mat difference;
        cv::absdiff(r.color_bgr, reference.color_bgr, difference);
        return cv::mean(difference, where.empty() ? cv::noArray() : where)[1];
    };
    std::vector<cv::Mat> darkened_channels;
    cv::split(darkened, darkened_channels);
    const cv::Mat occluded = darkened_channels[1];
    std::printf("mean |estimate - 64 rays| in 8-bit sRGB, whole image / the %d darkened pixels: 4 rays %.2f / %.2f, 1 ray %.2f / %.2f\n",
                cv::countNonZero(occluded), error(cheap, {}), error(cheap, occluded), error(cheapest, {}), error(cheapest, occluded));
    EXPECT_LT(error(cheap, {}), 2.0) << "4 rays filtered";
    EXPECT_LT(error(cheap, occluded), 1.6) << "4 rays filtered";
    EXPECT_LT(error(cheapest, occluded), 1.8) << "1 ray filtered";
    EXPECT_GT(error(open, occluded), 2 * error(cheapest, occluded)) << "no occlusion at all";
    const cv::Mat ball = open.instance_ids == 1;
    EXPECT_LT(cv::mean(cheap.color_bgr, ball)[1], cv::mean(open.color_bgr, ball)[1]) << "the ball's rim, 2 cm from the floor";
    EXPECT_EQ(cv::norm(cheap.instance_ids != open.instance_ids, cv::NORM_L1), 0);
}

// A bright square in focus at 0.3 m in front of a striped wall at 1.2 m: with an aperture the
// stripes blur and the square's edge stays sharp.
TEST(QualityTest, DefocusBlursWhatIsOutOfFocusAndKeepsTheFocusSharp) {
    Renderer renderer(2);
    scene::FrameDescription frame = AmbientOnly(AxisFrame(161, 121, 200), 1);
    for (int i = 0; i < 12; ++i) {
        frame.instances.push_back(At(SquareAsset(0.025, 10 + i, i % 2 ? 0.9f : 0.05f), {-0.55 + 0.05 * i, 0, 1.2}, static_cast<uint16_t>(10 + i)));
    }
    frame.instances.push_back(At(SquareAsset(0.03, 2, 1.0f), {0.06, 0.0, 0.3}, 2));
    frame.color_sensor = scene::ColorSensor{};
    const RenderedFrame sharp = renderer.Render(frame);
    // The wall's discs: radius 200 * 0.04 * |1/0.3 - 1/1.2| / 2 = 10 px; the square's: none.
    frame.color_sensor->aperture_m = 0.04f;
    frame.color_sensor->focus_distance_m = 0.3f;
    const RenderedFrame blurred = renderer.Render(frame);
    const auto contrast = [](const RenderedFrame& r, int x0, int x1, int y) {
        int lo = 255, hi = 0;
        for (int x = x0; x < x1; ++x) {
            lo = std::min<int>(lo, r.color_bgr.at<cv::Vec3b>(y, x)[1]);
            hi = std::max<int>(hi, r.color_bgr.at<cv::Vec3b>(y, x)[1]);
        }
        return hi - lo;
    };
    // The stripes (8 px wide at 1.2 m, pixels 4-84) on the left, far from the square (100-140).
    const int y = 60;
    EXPECT_GT(contrast(sharp, 20, 70, y), 150);
    EXPECT_LT(contrast(blurred, 20, 70, y), contrast(sharp, 20, 70, y) / 2);
    for (const int x : {98, 102, 120, 138, 142}) {
        EXPECT_NEAR(blurred.color_bgr.at<cv::Vec3b>(y, x)[1], sharp.color_bgr.at<cv::Vec3b>(y, x)[1], 2) << "at the square's edge, x = " << x;
    }
    EXPECT_EQ(cv::norm(sharp.instance_ids != blurred.instance_ids, cv::NORM_L1), 0);
}

}  // namespace
}  // namespace berrysynth::renderer
