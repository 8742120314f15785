#include "estimator/sample_set.h"

#include <gtest/gtest.h>

#include <cmath>

namespace berrysynth::estimator {
namespace {

TEST(SampleSetTest, JitterBoxMovesEachEdgeWithinItsFractionDeterministically) {
    const std::array<int, 4> box = {100, 50, 40, 20};
    EXPECT_EQ(JitterBox(box, 0, 1, 7), (std::array<double, 4>{100, 50, 40, 20}));
    int moved_left = 0, moved_right = 0;
    for (int64_t id = 1; id <= 200; ++id) {
        const std::array<double, 4> a = JitterBox(box, 0.05, 1, id);
        EXPECT_EQ(a, JitterBox(box, 0.05, 1, id));  // (seed, id) alone decide
        // Edges: left x, right x + w, top y, bottom y + h, each within 5 % of the side.
        EXPECT_LE(std::abs(a[0] - 100), 0.05 * 40);
        EXPECT_LE(std::abs(a[0] + a[2] - 140), 0.05 * 40);
        EXPECT_LE(std::abs(a[1] - 50), 0.05 * 20);
        EXPECT_LE(std::abs(a[1] + a[3] - 70), 0.05 * 20);
        moved_left += a[0] < 100 ? -1 : 1;
        moved_right += a[0] + a[2] < 140 ? -1 : 1;
        // 10 % moves the same edges twice as far.
        const std::array<double, 4> b = JitterBox(box, 0.10, 1, id);
        for (int k = 0; k < 4; ++k) EXPECT_NEAR(b[k] - box[k], 2 * (a[k] - box[k]), 1e-9) << k;
        EXPECT_NE(JitterBox(box, 0.05, 2, id), a);  // another seed, other jitter
    }
    // Centred draws: about as many edges move in as out (200 draws: |sum| < 3 sigma).
    EXPECT_LT(std::abs(moved_left), 43);
    EXPECT_LT(std::abs(moved_right), 43);
}

TEST(SampleSetTest, CropBoxCentresDepthOnTheBoxOrOnTheFruitsMask) {
    // A 20 x 20 box whose central half is at 0.5 m, the rest at 0.55 m; the fruit's mask covers
    // only a 0.55 m corner. The depth channel at that corner is 0 relative to the mask's median,
    // (0.55 - 0.5) / depth_scale_m relative to the box's central half.
    cv::Mat bgr(40, 40, CV_8UC3, cv::Scalar(10, 20, 30));
    cv::Mat depth(40, 40, CV_32F, cv::Scalar(0.55f));
    depth(cv::Rect(15, 15, 10, 10)).setTo(0.5f);
    cv::Mat ids(40, 40, CV_16U, cv::Scalar(0));
    ids(cv::Rect(10, 10, 4, 4)).setTo(3);
    ModelConfig config;
    config.crop.input_size_px = 32;
    config.crop.margin = 0;
    config.ray_frame = false;
    const std::array<double, 4> box = {10, 10, 20, 20};
    const scene::CameraIntrinsics camera;
    std::vector<float> by_box(4 * 32 * 32), by_mask(4 * 32 * 32);
    Sample s;
    EXPECT_TRUE(CropBox(bgr, depth, nullptr, 0, box, camera, config, s, by_box.data())
                    .depth_reference);
    EXPECT_TRUE(
        CropBox(bgr, depth, &ids, 3, box, camera, config, s, by_mask.data()).depth_reference);
    const float* d_box = by_box.data() + 3 * 32 * 32;
    const float* d_mask = by_mask.data() + 3 * 32 * 32;
    EXPECT_NEAR(d_box[0], 0.05 / config.crop.depth_scale_m, 1e-5);  // crop pixel (0, 0): 0.55 m
    EXPECT_NEAR(d_mask[0], 0, 1e-6);
    EXPECT_NEAR(d_box[16 * 32 + 16], 0, 1e-6);  // the centre: 0.5 m
    EXPECT_NEAR(d_mask[16 * 32 + 16], -0.05 / config.crop.depth_scale_m, 1e-5);
    // The colour channels do not depend on the reference.
    for (int k = 0; k < 3 * 32 * 32; ++k) ASSERT_EQ(by_box[k], by_mask[k]) << k;
}

}  // namespace
}  // namespace berrysynth::estimator
