// The background picture's crop, flips and jitter, from a spec through SampleFrame and the
// renderer: test-made pictures whose pixels say where they came from, checked in the frame.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "renderer/renderer.h"
#include "scene/sampler.h"
#include "tests/test_paths.h"

namespace berrysynth::renderer {
namespace {

constexpr int kWidth = 320, kHeight = 240;

class BackdropTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = testing::ScratchDir();  // its own: ctest runs this fixture's tests at once
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }

    // The picture of the specs made after it, in a folder of its own: the renderer keeps
    // pictures by file name.
    void Picture(const cv::Mat& bgr) {
        pictures_ = "pictures_" + std::to_string(++count_);
        std::filesystem::create_directories(dir_ / pictures_);
        ASSERT_TRUE(cv::imwrite((dir_ / pictures_ / "p.png").string(), bgr));
    }
    // The spec's frames with `keys` in `background`; the berry is behind the camera, so that
    // every pixel shows the picture.
    scene::SceneSpec Spec(const std::string& keys) const {
        return scene::ParseSceneSpec(
            "camera:\n  intrinsics: {width: " + std::to_string(kWidth) +
                ", height: " + std::to_string(kHeight) + ", fx: 150, fy: 150}\n"
                "  look_at: {eye: [0, 0, 0.1], target: [0, 1, 0.1]}\n"
                "background: {images: " + pictures_ + ", " + keys + "}\n"
                "fruit:\n  - {mesh: " +
                (testing::SourceDir() / "assets/strawberry/conical_01.ply").string() +
                ", stem: [0, 0, 0], tip: [0, 0, -0.0319], position: [0, -1, 0.1]}\n",
            dir_ / "spec.yaml");
    }
    cv::Mat Render(const scene::SceneSpec& spec, int frame, scene::FrameDescription* f = nullptr) {
        const scene::AssetLibrary assets(spec);
        const scene::FrameDescription d = scene::SampleFrame(spec, assets, frame);
        if (f) *f = d;
        return renderer_.Render(d).color_bgr;
    }

    std::filesystem::path dir_;
    std::string pictures_;
    int count_ = 0;
    Renderer renderer_{1};
};

// Where a frame pixel samples the picture (m x n): Backdrop::Covering's geometry, then OpenCV's
// linear resize, whose pixel u of a side of n samples the picture at (u + 0.5) m / n - 0.5.
cv::Point2d Source(const scene::FrameDescription::BackgroundImage& b, int m, int n, int x, int y) {
    const double scale = b.crop_scale * std::max(double(kWidth) / m, double(kHeight) / n);
    const int w = std::max(kWidth, int(std::ceil(m * scale)));
    const int h = std::max(kHeight, int(std::ceil(n * scale)));
    const int left = std::min(w - kWidth, int(std::floor(b.crop_x * (w - kWidth))));
    const int top = std::min(h - kHeight, int(std::floor(b.crop_y * (h - kHeight))));
    const int u = left + (b.flip_horizontal ? kWidth - 1 - x : x);
    const int v = top + (b.flip_vertical ? kHeight - 1 - y : y);
    return {std::clamp((u + 0.5) * m / w - 0.5, 0.0, m - 1.0),
            std::clamp((v + 0.5) * n / h - 0.5, 0.0, n - 1.0)};
}

// A 256 x 128 picture whose red is its column and green twice its row: after the linear resize
// a frame pixel's red and green say which picture point it shows. Each frame draws its crop
// scale, place and flips; every sampled pixel shows the point that they put there. Without the
// keys, the centre at the covering scale, as before them.
TEST_F(BackdropTest, CropAndFlipsMoveThePictureAsDrawn) {
    cv::Mat ramp(128, 256, CV_8UC3);
    for (int y = 0; y < ramp.rows; ++y) {
        for (int x = 0; x < ramp.cols; ++x) ramp.at<cv::Vec3b>(y, x) = cv::Vec3b(0, 2 * y, x);
    }
    Picture(ramp);
    const scene::SceneSpec drawn = Spec(
        "crop_scale: {uniform: [1, 3]}, crop_x: {uniform: [0, 1]}, crop_y: {uniform: [0, 1]}, "
        "flip_horizontal: 0.5, flip_vertical: 0.5");
    int flips = 0;
    for (int frame = 0; frame < 7; ++frame) {
        scene::FrameDescription f;
        const cv::Mat out = Render(frame < 6 ? drawn : Spec("jitter: {}"), frame, &f);
        const auto& b = *f.background_image;
        flips += b.flip_horizontal + b.flip_vertical;
        ASSERT_EQ(f.draws.size(), frame < 6 ? 5u : 0u);
        for (int y = 0; y < kHeight; y += 17) {
            for (int x = 0; x < kWidth; x += 13) {
                const cv::Point2d p = Source(b, 256, 128, x, y);
                const cv::Vec3b px = out.at<cv::Vec3b>(y, x);
                ASSERT_NEAR(px[2], p.x, 1.01) << "frame " << frame << " at " << x << ", " << y;
                ASSERT_NEAR(px[1], 2 * p.y, 2.01) << "frame " << frame << " at " << x << ", " << y;
            }
        }
    }
    EXPECT_GT(flips, 0);
    EXPECT_LT(flips, 12);
}

// Each jitter key on flat pictures, against the colours it must give.
TEST_F(BackdropTest, JitterChangesThePictureAsDrawn) {
    const auto at = [](const cv::Mat& m, int x) { return m.at<cv::Vec3b>(kHeight / 2, x); };
    Picture(cv::Mat(64, 64, CV_8UC3, cv::Scalar(40, 80, 160)));
    EXPECT_EQ(at(Render(Spec("jitter: {}"), 0), 5), cv::Vec3b(40, 80, 160));
    EXPECT_EQ(at(Render(Spec("jitter: {brightness: 0.5}"), 0), 5), cv::Vec3b(20, 40, 80));
    EXPECT_EQ(at(Render(Spec("jitter: {brightness: 2}"), 0), 5), cv::Vec3b(80, 160, 255));
    // Rec. 601 grey of (R, G, B) = (160, 80, 40): 99.3.
    EXPECT_EQ(at(Render(Spec("jitter: {saturation: 0}"), 0), 5), cv::Vec3b(99, 99, 99));
    Picture(cv::Mat(64, 64, CV_8UC3, cv::Scalar(0, 0, 200)));
    const cv::Vec3b green = at(Render(Spec("jitter: {hue_deg: 120}"), 0), 5);
    EXPECT_EQ(green, cv::Vec3b(0, 200, 0));
    EXPECT_EQ(at(Render(Spec("jitter: {hue_deg: -120}"), 0), 5), cv::Vec3b(200, 0, 0));
    // Halves of grey 50 and 150 (mean 100): contrast 0.5 halves their distance from the mean.
    cv::Mat halves(64, 64, CV_8UC3, cv::Scalar(50, 50, 50));
    halves.colRange(32, 64).setTo(cv::Scalar(150, 150, 150));
    Picture(halves);
    const cv::Mat low = Render(Spec("jitter: {contrast: 0.5}"), 0);
    EXPECT_EQ(at(low, 5), cv::Vec3b(75, 75, 75));
    EXPECT_EQ(at(low, kWidth - 5), cv::Vec3b(125, 125, 125));
    // A drawn brightness: each frame's picture is its own draw's.
    const scene::SceneSpec drawn = Spec("jitter: {brightness: {uniform: [0.2, 0.8]}}");
    for (int frame = 0; frame < 3; ++frame) {
        scene::FrameDescription f;
        const cv::Mat out = Render(drawn, frame, &f);
        ASSERT_EQ(f.draws.size(), 1u);
        EXPECT_NEAR(at(out, 5)[0], 50 * f.draws[0].second, 0.51);
        EXPECT_NEAR(at(out, kWidth - 5)[0], 150 * f.draws[0].second, 0.51);
    }
}

// background.ground.material drawn per frame changes the rendered plane: over a few frames both
// materials come up, and the soil's pixels are brown and far brighter than the black mulch's.
TEST(GroundTest, ADrawnMaterialChangesTheRenderedGround) {
    const scene::SceneSpec spec = scene::ParseSceneSpec(
        "camera:\n  intrinsics: {width: 96, height: 72, fx: 90, fy: 90}\n"
        "  look_at: {eye: [0, -0.3, 0.3], target: [0, 0, 0]}\n"
        "background: {ground: {material: {choice: [soil, plastic_mulch]}}}\n"
        "fruit:\n  - {mesh: " + (testing::SourceDir() / "assets/strawberry/conical_01.ply").string() +
            ", stem: [0, 0, 0], tip: [0, 0, -0.0319], position: [0, 0, 0.05]}\n",
        testing::SourceDir() / "scenes/ground.yaml");
    const scene::AssetLibrary assets(spec);
    Renderer renderer(1);
    cv::Scalar mean[2];
    bool seen[2] = {false, false};
    for (int frame = 0; frame < 12 && !(seen[0] && seen[1]); ++frame) {
        const scene::FrameDescription f = scene::SampleFrame(spec, assets, frame);
        ASSERT_EQ(f.draws.size(), 1u);
        const int kind = static_cast<int>(f.draws[0].second);  // 0 soil, 1 plastic_mulch
        const RenderedFrame out = renderer.Render(f);
        const cv::Mat ground = out.instance_ids == f.instances.back().instance_id;
        ASSERT_GT(cv::countNonZero(ground), 96 * 72 / 2);
        mean[kind] = cv::mean(out.color_bgr, ground);
        seen[kind] = true;
    }
    ASSERT_TRUE(seen[0] && seen[1]);
    EXPECT_GT(mean[0][2], 3 * mean[1][2]) << "soil " << mean[0] << ", mulch " << mean[1];
    EXPECT_GT(mean[0][2], mean[0][0] + 10) << "soil is brown: " << mean[0];
}

// A drawn background.color is the sky's pixels, and a drawn ground colour the plane's: frames
// that draw more red show a redder ground.
TEST(GroundTest, DrawnColoursReachTheRenderedFrame) {
    const scene::SceneSpec spec = scene::ParseSceneSpec(
        "camera:\n  intrinsics: {width: 96, height: 72, fx: 90, fy: 90}\n"
        "  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.05]}\n"
        "background: {color: [0.2, {uniform: [0.1, 0.9]}, 0.6], "
        "ground: {color: [{choice: [0.1, 0.9]}, 0.3, 0.2], size_m: 0.6}}\n"
        "fruit:\n  - {mesh: " + (testing::SourceDir() / "assets/strawberry/conical_01.ply").string() +
            ", stem: [0, 0, 0], tip: [0, 0, -0.0319], position: [0, 0, 0.05]}\n",
        testing::SourceDir() / "scenes/ground.yaml");
    const scene::AssetLibrary assets(spec);
    Renderer renderer(1);
    double red[2] = {0, 0};
    int frames[2] = {0, 0};
    for (int frame = 0; frame < 10; ++frame) {
        const scene::FrameDescription f = scene::SampleFrame(spec, assets, frame);
        const RenderedFrame out = renderer.Render(f);
        double sky = 0, ground_red = 0;
        for (const auto& [path, value] : f.draws) {
            if (path == "background.color.1") sky = value;
            if (path == "background.ground.color.0") ground_red = value;
        }
        // The top rows look over the 0.6 m plane at the sky.
        ASSERT_EQ(out.instance_ids.at<uint16_t>(0, 48), 0);
        EXPECT_NEAR(out.color_bgr.at<cv::Vec3b>(0, 48)[1], 255 * sky, 0.51);
        const cv::Mat ground = out.instance_ids == f.instances.back().instance_id;
        ASSERT_GT(cv::countNonZero(ground), 200);
        const cv::Scalar mean = cv::mean(out.color_bgr, ground);
        red[ground_red > 0.5] += mean[2] / mean[1];
        ++frames[ground_red > 0.5];
    }
    ASSERT_TRUE(frames[0] > 0 && frames[1] > 0);
    EXPECT_GT(red[1] / frames[1], 2 * red[0] / frames[0]);
}

}  // namespace
}  // namespace berrysynth::renderer
