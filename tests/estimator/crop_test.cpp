#include "estimator/crop.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

namespace berrysynth::estimator {
namespace {

ModelConfig Config(Modality modality, int size, double margin) {
    ModelConfig c;
    c.modality = modality;
    c.crop.input_size_px = size;
    c.crop.margin = margin;
    return c;
}

TEST(CropTest, WindowIsASquareAroundTheBoxWithMarginPerSide) {
    // Box x 100..139, y 50..69 (w 40, h 20): centre (119.5, 59.5), side 40 * 1.3 = 52.
    const CropWindow w = SquareCropWindow(std::array<int, 4>{100, 50, 40, 20}, 0.15);
    EXPECT_DOUBLE_EQ(w.side_px, 52);
    EXPECT_DOUBLE_EQ(w.Centre().x(), 119.5);
    EXPECT_DOUBLE_EQ(w.Centre().y(), 59.5);
    // The box's outer pixel edges (99.5 and 139.5) land 0.15 / 1.3 of the crop in from its edges.
    const int n = 64;
    const double inset = n * 0.15 / 1.3;
    const Eigen::Vector2d left_top = w.SourceToCrop({99.5, 49.5}, n);
    const Eigen::Vector2d right_bottom = w.SourceToCrop({139.5, 69.5}, n);
    EXPECT_NEAR(left_top.x(), inset - 0.5, 1e-9);  // output pixel edges are at j - 0.5
    EXPECT_NEAR(right_bottom.x(), n - inset - 0.5, 1e-9);
    EXPECT_NEAR(left_top.y() + right_bottom.y(), n - 1, 1e-9);  // the short side is centred
    EXPECT_NEAR(right_bottom.y() - left_top.y(), n * 20 / 52.0, 1e-9);
    const Eigen::Vector2d back = w.CropToSource(w.SourceToCrop({123.25, 61.5}, n), n);
    EXPECT_NEAR(back.x(), 123.25, 1e-9);
    EXPECT_NEAR(back.y(), 61.5, 1e-9);
}

TEST(CropTest, TheBoxContentLandsWhereTheGeometrySays) {
    // A white box on black; the crop's white region must span the predicted pixels.
    cv::Mat bgr(240, 320, CV_8UC3, cv::Scalar(0, 0, 0));
    const std::array<int, 4> box = {100, 60, 52, 52};
    bgr(cv::Rect(box[0], box[1], box[2], box[3])).setTo(cv::Scalar(255, 255, 255));
    const ModelConfig config = Config(Modality::kRgb, 64, 0.15);
    const CropWindow w = SquareCropWindow(box, config.crop.margin);  // side 67.6 px
    const cv::Mat crop = MakeCrop(bgr, cv::Mat(), std::nullopt, w, config);
    ASSERT_EQ(crop.type(), CV_32FC3);
    const double first = w.SourceToCrop({box[0] - 0.5, 0}, 64).x() + 0.5;  // 7.38: the white edge
    const double last = w.SourceToCrop({box[0] + box[2] - 0.5, 0}, 64).x() + 0.5;
    const float white = (1 - 0.5f) / 0.25f, black = (0 - 0.5f) / 0.25f;
    for (int j = 0; j < 64; ++j) {
        const float v = crop.at<cv::Vec3f>(32, j)[1];
        if (j + 0.5 < first - 1.0 || j + 0.5 > last + 1.0) {
            EXPECT_NEAR(v, black, 1e-4) << "column " << j;
        } else if (j + 0.5 > first + 1.0 && j + 0.5 < last - 1.0) {
            EXPECT_NEAR(v, white, 1e-4) << "column " << j;
        }
    }
    // Symmetric about the centre, as the box is.
    for (int j = 0; j < 32; ++j)
        EXPECT_NEAR(crop.at<cv::Vec3f>(32, j)[0], crop.at<cv::Vec3f>(32, 63 - j)[0], 1e-3);
}

TEST(CropTest, ChannelsStayApartInBgrOrder) {
    cv::Mat bgr(50, 50, CV_8UC3, cv::Scalar(255, 128, 0));
    const cv::Mat crop = MakeCrop(bgr, cv::Mat(), std::nullopt,
                                  SquareCropWindow(std::array<int, 4>{10, 10, 30, 30}, 0.1),
                                  Config(Modality::kRgb, 32, 0.1));
    const cv::Vec3f c = crop.at<cv::Vec3f>(16, 16);
    EXPECT_NEAR(c[0], (1 - 0.5) / 0.25, 1e-4);
    EXPECT_NEAR(c[1], (128 / 255.0 - 0.5) / 0.25, 1e-4);
    EXPECT_NEAR(c[2], (0 - 0.5) / 0.25, 1e-4);
    const cv::Vec3b back = CropToBgr8(crop).at<cv::Vec3b>(16, 16);
    EXPECT_EQ(back, cv::Vec3b(255, 128, 0));
}

TEST(CropTest, OutsideTheImageIsZero) {
    cv::Mat bgr(100, 100, CV_8UC3, cv::Scalar(200, 200, 200));
    const ModelConfig config = Config(Modality::kRgb, 32, 0.5);
    const cv::Mat crop = MakeCrop(bgr, cv::Mat(), std::nullopt,
                                  SquareCropWindow(std::array<int, 4>{0, 0, 20, 20}, 0.5), config);
    // Window side 40 from u = -10.5: its first 10 source px (8 output px) lie outside the image.
    EXPECT_EQ(crop.at<cv::Vec3f>(5, 5)[0], 0.0f);
    EXPECT_NEAR(crop.at<cv::Vec3f>(20, 20)[0], (200 / 255.0 - 0.5) / 0.25, 1e-4);
}

TEST(CropTest, DepthIsRelativeToTheFruitsMedianAndScaled) {
    CropConfig c;
    c.depth_scale_m = 0.03;
    c.depth_clamp = 3;
    EXPECT_NEAR(NormaliseDepth(0.53f, 0.5, c), 1.0f, 1e-5);
    EXPECT_NEAR(NormaliseDepth(0.485f, 0.5, c), -0.5f, 1e-5);
    EXPECT_FLOAT_EQ(NormaliseDepth(2.0f, 0.5, c), 3.0f);           // the background is clamped
    EXPECT_FLOAT_EQ(NormaliseDepth(0.0f, 0.5, c), 0.0f);           // invalid
    EXPECT_FLOAT_EQ(NormaliseDepth(0.6f, std::nullopt, c), 0.0f);  // no reference
}

TEST(CropTest, MedianVisibleDepthUsesOnlyTheFruitsValidPixels) {
    cv::Mat depth(10, 10, CV_32F, cv::Scalar(2.0f));  // background
    cv::Mat ids(10, 10, CV_16U, cv::Scalar(0));
    const float fruit_depths[] = {0.50f, 0.51f, 0.52f, 0.0f /* hole */, 0.53f};
    for (int k = 0; k < 5; ++k) {
        depth.at<float>(4, 2 + k) = fruit_depths[k];
        ids.at<uint16_t>(4, 2 + k) = 7;
    }
    ids.at<uint16_t>(5, 5) = 8;  // another instance in the box
    depth.at<float>(5, 5) = 0.1f;
    const std::optional<double> median = MedianReferenceDepthM(depth, &ids, 7, {0, 0, 10, 10});
    ASSERT_TRUE(median);
    EXPECT_FLOAT_EQ(static_cast<float>(*median), 0.52f);  // upper median of 0.50 0.51 0.52 0.53
    EXPECT_FALSE(MedianReferenceDepthM(depth, &ids, 9, {0, 0, 10, 10}));
    // Without instances: the box's central half (rows and columns 2..6 of a 10 px box minus edges).
    cv::Mat plane(10, 10, CV_32F, cv::Scalar(2.0f));
    plane(cv::Rect(2, 2, 5, 5)).setTo(0.4f);
    EXPECT_FLOAT_EQ(static_cast<float>(*MedianReferenceDepthM(plane, nullptr, 0, {0, 0, 10, 10})),
                    0.4f);
}

TEST(CropTest, DepthChannelKeepsHolesAtZero) {
    cv::Mat bgr(60, 60, CV_8UC3, cv::Scalar(10, 20, 30));
    cv::Mat depth(60, 60, CV_32F, cv::Scalar(0.53f));
    depth(cv::Rect(0, 0, 30, 60)).setTo(0.0f);  // left half invalid
    const ModelConfig config = Config(Modality::kRgbd, 32, 0.0);
    const cv::Mat crop = MakeCrop(
        bgr, depth, 0.5, SquareCropWindow(std::array<int, 4>{10, 10, 40, 40}, 0.0), config);
    ASSERT_EQ(crop.type(), CV_32FC4);
    EXPECT_EQ(crop.at<cv::Vec4f>(16, 2)[3], 0.0f);
    EXPECT_NEAR(crop.at<cv::Vec4f>(16, 30)[3], 1.0f, 1e-5);
    // Exactly one transition column: nearest sampling never blends a hole into valid depth.
    for (int j = 0; j < 32; ++j) {
        const float d = crop.at<cv::Vec4f>(16, j)[3];
        EXPECT_TRUE(d == 0.0f || std::abs(d - 1.0f) < 1e-5) << j;
    }
}

TEST(CropTest, MaskCropMarksTheFruitsOwnPixels) {
    cv::Mat ids(100, 100, CV_16U, cv::Scalar(0));
    ids(cv::Rect(40, 40, 20, 20)).setTo(5);
    ids(cv::Rect(60, 40, 10, 20)).setTo(6);  // a neighbour
    const cv::Mat m =
        MakeMaskCrop(ids, 5, SquareCropWindow(std::array<int, 4>{40, 40, 20, 20}, 0.5), 40);
    ASSERT_EQ(m.type(), CV_8UC1);
    EXPECT_EQ(m.at<uint8_t>(20, 20), 1);
    EXPECT_EQ(m.at<uint8_t>(20, 35), 0);  // the neighbour
    EXPECT_EQ(m.at<uint8_t>(2, 2), 0);
    EXPECT_EQ(cv::countNonZero(m), 400);  // 20 x 20 source px at 1 px per px
}

TEST(CropTest, RayFrameTakesTheCropRayToZ) {
    scene::CameraIntrinsics k;  // 640 x 480, f 616, centre (319.5, 239.5)
    EXPECT_TRUE(RayFromCamera(k, {319.5, 239.5}).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
    const Eigen::Vector2d uv(600, 100);
    const Eigen::Vector3d ray =
        Eigen::Vector3d((600 - 319.5) / 616, (100 - 239.5) / 616, 1).normalized();
    const Eigen::Matrix3d r = RayFromCamera(k, uv);
    EXPECT_TRUE((r * ray).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
    EXPECT_NEAR(r.determinant(), 1, 1e-12);
}

}  // namespace
}  // namespace berrysynth::estimator
