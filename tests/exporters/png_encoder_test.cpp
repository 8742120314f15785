#include "exporters/png_encoder.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

namespace berrysynth::exporters {
namespace {

cv::Mat Decode(const std::string& png) {
    return cv::imdecode(cv::Mat(1, static_cast<int>(png.size()), CV_8U, const_cast<char*>(png.data())), cv::IMREAD_UNCHANGED);
}

void ExpectRoundTrip(const cv::Mat& image) {
    const cv::Mat back = Decode(EncodePng(image));
    ASSERT_FALSE(back.empty());
    ASSERT_EQ(back.type(), image.type());
    ASSERT_EQ(back.size(), image.size());
    EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0);
}

TEST(PngEncoderTest, RandomImagesOfEveryTypeDecodeExactly) {
    cv::RNG rng(7);
    for (int type : {CV_8UC1, CV_8UC3, CV_16UC1}) {
        for (const cv::Size size : {cv::Size(1, 1), cv::Size(7, 3), cv::Size(640, 480), cv::Size(33, 1000)}) {
            cv::Mat image(size, type);
            rng.fill(image, cv::RNG::UNIFORM, 0, type == CV_16UC1 ? 65536 : 256);
            SCOPED_TRACE(testing::Message() << "type " << type << " size " << size);
            ExpectRoundTrip(image);
        }
    }
}

TEST(PngEncoderTest, ChannelOrderAndByteOrderArePngs) {
    // BGR in memory must read back as the same BGR (PNG stores RGB); 16-bit is big-endian.
    cv::Mat bgr(2, 2, CV_8UC3, cv::Scalar(10, 20, 30));
    ExpectRoundTrip(bgr);
    cv::Mat depth(2, 2, CV_16UC1, cv::Scalar(0x1234));
    ExpectRoundTrip(depth);
}

TEST(PngEncoderTest, FlatImagesCompress) {
    const cv::Mat flat = cv::Mat::zeros(480, 640, CV_16UC1);
    EXPECT_LT(EncodePng(flat).size(), 5000u);  // 600 kB of zeros
}

}  // namespace
}  // namespace berrysynth::exporters
