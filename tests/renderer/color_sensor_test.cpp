#include "renderer/color_sensor.h"

#include <gtest/gtest.h>

#include "scene/color.h"

namespace berrysynth::renderer {
namespace {

scene::CameraIntrinsics Camera(int width, int height) {
    scene::CameraIntrinsics k;
    k.width = width;
    k.height = height;
    k.fx = k.fy = 300;
    k.cx = (width - 1) / 2.0;
    k.cy = (height - 1) / 2.0;
    return k;
}

// Flat patches at three signal levels: the variance of the measured electrons is the signal
// (shot noise) plus the read noise squared, within 8 % (the 8-bit output adds a little; 240k
// samples leave a sampling error of ~0.3 %), and the mean stays at the signal.
TEST(ColorSensorTest, NoiseVarianceIsSignalPlusReadNoiseSquaredOnAFlatPatch) {
    scene::ColorSensor sensor;
    sensor.full_well_e = 2000;
    sensor.read_noise_e = 6;
    const scene::CameraIntrinsics k = Camera(400, 200);
    for (const int level : {60, 128, 200}) {
        cv::Mat image(k.height, k.width, CV_8UC3, cv::Scalar(level, level, level));
        ApplyColorSensor(sensor, k, 11, image);
        double sum = 0, sum2 = 0;
        const double n = 3.0 * image.total();
        for (int y = 0; y < image.rows; ++y) {
            for (int x = 0; x < image.cols; ++x) {
                for (int c = 0; c < 3; ++c) {
                    const double e = scene::SrgbToLinear(image.at<cv::Vec3b>(y, x)[c] / 255.0f) * sensor.full_well_e;
                    sum += e;
                    sum2 += e * e;
                }
            }
        }
        const double signal = scene::SrgbToLinear(level / 255.0f) * sensor.full_well_e;
        const double mean = sum / n, variance = sum2 / n - mean * mean;
        const double expected = signal + sensor.read_noise_e * sensor.read_noise_e;
        EXPECT_NEAR(mean, signal, 0.01 * signal) << "level " << level;
        EXPECT_NEAR(variance, expected, 0.08 * expected) << "level " << level << ": signal " << signal << " e";
    }
}

TEST(ColorSensorTest, NoiseComesFromTheSeedAlone) {
    scene::ColorSensor sensor;
    sensor.full_well_e = 500;
    const scene::CameraIntrinsics k = Camera(64, 48);
    const cv::Mat flat(k.height, k.width, CV_8UC3, cv::Scalar(90, 120, 150));
    cv::Mat a = flat.clone(), b = flat.clone(), c = flat.clone();
    ApplyColorSensor(sensor, k, 5, a);
    ApplyColorSensor(sensor, k, 5, b);
    ApplyColorSensor(sensor, k, 6, c);
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
    EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0);
    EXPECT_GT(cv::norm(a, flat, cv::NORM_L1), 0);
}

// Without noise: the principal point keeps its value, the farthest corner loses `vignetting`
// of its light, and half-way out about a quarter of that.
TEST(ColorSensorTest, VignettingFallsOffWithTheSquaredRadius) {
    scene::ColorSensor sensor;
    sensor.vignetting = 0.4f;
    const scene::CameraIntrinsics k = Camera(401, 301);
    cv::Mat image(k.height, k.width, CV_8UC3, cv::Scalar(200, 200, 200));
    ApplyColorSensor(sensor, k, 1, image);
    const auto linear = [&](int x, int y) { return scene::SrgbToLinear(image.at<cv::Vec3b>(y, x)[0] / 255.0f); };
    const double full = scene::SrgbToLinear(200 / 255.0f);
    EXPECT_NEAR(linear(200, 150), full, 0.005);
    EXPECT_NEAR(linear(0, 0) / full, 1 - 0.4 * (200.0 * 200 + 150 * 150) / (200.5 * 200.5 + 150.5 * 150.5), 0.01);
    EXPECT_NEAR(linear(100, 75) / full, 1 - 0.4 * (100.0 * 100 + 75 * 75) / (200.5 * 200.5 + 150.5 * 150.5), 0.01);
}

// Left alone, the sensor changes nothing (the defaults keep today's images).
TEST(ColorSensorTest, DefaultSensorLeavesTheImageAsItIs) {
    const scene::CameraIntrinsics k = Camera(32, 24);
    cv::Mat image(k.height, k.width, CV_8UC3);
    cv::randu(image, 0, 256);
    const cv::Mat before = image.clone();
    ApplyColorSensor(scene::ColorSensor{}, k, 3, image);
    EXPECT_EQ(cv::norm(image, before, cv::NORM_INF), 0);
}

}  // namespace
}  // namespace berrysynth::renderer
