#include "exporters/rle.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "scene/rng.h"

namespace berrysynth::exporters {
namespace {

// 13 characters make a 65-bit count; decoding one once shifted past 64 bits (tools/fuzz).
TEST(RleTest, OverlongCountIsMalformed) {
    EXPECT_FALSE(FromCompressedString(std::string(12, '`') + "@", 4, 4).has_value());
    EXPECT_FALSE(FromCompressedString(std::string(7, 'o') + "0", 4, 4).has_value());
}

TEST(RleTest, DatasetContractSmallVector) {
    // DATASET.md: a 4x3 mask with columns [0,0,1,1] [1,1,1,0] [0,0,0,0].
    cv::Mat mask = (cv::Mat_<uint8_t>(4, 3) << 0, 1, 0, 0, 1, 0, 1, 1, 0, 1, 0, 0);
    const Rle rle = EncodeMask(mask);
    EXPECT_EQ(rle.counts, (std::vector<uint32_t>{2, 5, 5}));
    EXPECT_EQ(ToCompressedString(rle.counts), "255");
    EXPECT_EQ(rle.Area(), 5);
    EXPECT_EQ(*rle.Bbox(), cv::Rect(0, 0, 2, 4));
}

TEST(RleTest, DatasetContractLargeVector) {
    EXPECT_EQ(ToCompressedString({100000, 37, 207158, 5}), "PeQ3U1fYZ6PO");
    const auto rle = FromCompressedString("PeQ3U1fYZ6PO", 480, 640);
    ASSERT_TRUE(rle.has_value());
    EXPECT_EQ(rle->counts, (std::vector<uint32_t>{100000, 37, 207158, 5}));
}

TEST(RleTest, RoundTripRandomMasks) {
    scene::Rng rng(7);
    for (int trial = 0; trial < 200; ++trial) {
        const int h = 1 + rng.UniformInt(40), w = 1 + rng.UniformInt(40);
        const double p = rng.Uniform();
        cv::Mat mask(h, w, CV_8U);
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) mask.at<uint8_t>(y, x) = rng.Uniform() < p;
        }
        const Rle rle = EncodeMask(mask);
        const auto back = FromCompressedString(ToCompressedString(rle.counts), h, w);
        ASSERT_TRUE(back.has_value());
        EXPECT_EQ(*back, rle);
        EXPECT_EQ(cv::countNonZero(Decode(*back) != mask), 0);
        EXPECT_EQ(rle.Area(), cv::countNonZero(mask));
        if (rle.Area() > 0) {
            std::vector<cv::Point> pixels;
            cv::findNonZero(mask, pixels);
            EXPECT_EQ(*rle.Bbox(), cv::boundingRect(pixels));
        }
    }
}

TEST(RleTest, EncodeLabelSelectsOneValue) {
    cv::Mat labels = (cv::Mat_<uint16_t>(2, 2) << 7, 3, 7, 0);
    EXPECT_EQ(EncodeLabel(labels, 7).counts, (std::vector<uint32_t>{0, 2, 2}));
    EXPECT_EQ(EncodeLabel(labels, 3).counts, (std::vector<uint32_t>{2, 1, 1}));
}

TEST(RleTest, EncodeLabelsMatchesEachMaskAlone) {
    // Blobs of 12 labels and single pixels, with labels in the first and the last pixel.
    cv::Mat labels = cv::Mat::zeros(37, 29, CV_16U);
    cv::RNG rng(5);
    for (int i = 0; i < 60; ++i) {
        const cv::Point p(rng.uniform(0, labels.cols), rng.uniform(0, labels.rows));
        cv::circle(labels, p, rng.uniform(0, 5), cv::Scalar(rng.uniform(1, 13)), cv::FILLED);
    }
    labels.at<uint16_t>(0, 0) = 40;
    labels.at<uint16_t>(36, 28) = 41;
    const std::unordered_map<uint16_t, Rle> all = EncodeLabels(labels);
    int present = 0;
    for (uint16_t v = 1; v <= 41; ++v) {
        const cv::Mat mask = labels == v;
        if (cv::countNonZero(mask) == 0) {
            EXPECT_FALSE(all.contains(v)) << v;
            EXPECT_EQ(EncodeLabel(labels, v).counts, std::vector<uint32_t>{37 * 29}) << v;
            continue;
        }
        ++present;
        ASSERT_TRUE(all.contains(v)) << v;
        EXPECT_EQ(all.at(v), EncodeMask(mask)) << v;
    }
    EXPECT_EQ(present, static_cast<int>(all.size()));
    EXPECT_GE(present, 10);
}

TEST(RleTest, RejectsMalformedStrings) {
    EXPECT_FALSE(FromCompressedString("255", 4, 4).has_value());    // sums to 12, not 16
    EXPECT_FALSE(FromCompressedString("2\x7f", 4, 3).has_value());  // outside '0'..'o'
    EXPECT_FALSE(FromCompressedString("o", 4, 3).has_value());      // continuation never ends
}

// The RLE fuzzer's finding crash-df1af4f1: pixels (0, 2) and (1, 2) of a 5x3 mask. Our box was
// right; OpenCV 4.6's boundingRect of the mask said width 1.
TEST(RleTest, BboxOfANarrowMask) {
    const auto rle = FromCompressedString("21403", 5, 3);
    ASSERT_TRUE(rle.has_value());
    EXPECT_EQ(rle->Area(), 2);
    EXPECT_EQ(*rle->Bbox(), cv::Rect(0, 2, 2, 1));
}

}  // namespace
}  // namespace berrysynth::exporters
