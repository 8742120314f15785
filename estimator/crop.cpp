#include "estimator/crop.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "scene/error.h"

namespace berrysynth::estimator {
namespace {

constexpr double kColourMean = 0.5;
constexpr double kColourStd = 0.25;

// The upper median; nullopt for no values.
std::optional<double> Median(std::vector<float>& values) {
    if (values.empty()) return std::nullopt;
    const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
    std::nth_element(values.begin(), mid, values.end());
    return *mid;
}

}  // namespace

Eigen::Vector2d CropWindow::SourceToCrop(const Eigen::Vector2d& uv, int input_size_px) const {
    const double scale = input_size_px / side_px;
    return {(uv.x() - left_u) * scale - 0.5, (uv.y() - top_v) * scale - 0.5};
}

Eigen::Vector2d CropWindow::CropToSource(const Eigen::Vector2d& ij, int input_size_px) const {
    const double scale = side_px / input_size_px;
    return {left_u + (ij.x() + 0.5) * scale, top_v + (ij.y() + 0.5) * scale};
}

CropWindow SquareCropWindow(const std::array<int, 4>& bbox, double margin) {
    return SquareCropWindow(
        std::array<double, 4>{static_cast<double>(bbox[0]), static_cast<double>(bbox[1]),
                              static_cast<double>(bbox[2]), static_cast<double>(bbox[3])},
        margin);
}

CropWindow SquareCropWindow(const std::array<double, 4>& bbox, double margin) {
    BERRYSYNTH_CHECK(bbox[2] > 0 && bbox[3] > 0 && margin >= 0);
    const double centre_u = bbox[0] + (bbox[2] - 1) / 2;
    const double centre_v = bbox[1] + (bbox[3] - 1) / 2;
    CropWindow w;
    w.side_px = std::max(bbox[2], bbox[3]) * (1 + 2 * margin);
    w.left_u = centre_u - w.side_px / 2;
    w.top_v = centre_v - w.side_px / 2;
    return w;
}

cv::Mat DepthToMetres(const cv::Mat& depth_u16, double depth_unit_m) {
    BERRYSYNTH_CHECK(depth_u16.type() == CV_16UC1 && depth_unit_m > 0);
    cv::Mat m;
    depth_u16.convertTo(m, CV_32F, depth_unit_m);
    return m;
}

std::optional<double> MedianReferenceDepthM(const cv::Mat& depth_m, const cv::Mat* instances,
                                            int instance_id, const std::array<int, 4>& bbox) {
    BERRYSYNTH_CHECK(depth_m.type() == CV_32FC1);
    BERRYSYNTH_CHECK(instances == nullptr ||
                     (instances->type() == CV_16UC1 && instances->size() == depth_m.size()));
    int x0 = bbox[0], y0 = bbox[1], x1 = bbox[0] + bbox[2], y1 = bbox[1] + bbox[3];
    if (instances == nullptr) {  // the central half of the box
        x0 = bbox[0] + bbox[2] / 4, x1 = x0 + std::max(1, bbox[2] / 2);
        y0 = bbox[1] + bbox[3] / 4, y1 = y0 + std::max(1, bbox[3] / 2);
    }
    x0 = std::max(x0, 0), y0 = std::max(y0, 0);
    x1 = std::min(x1, depth_m.cols), y1 = std::min(y1, depth_m.rows);
    std::vector<float> values;
    for (int v = y0; v < y1; ++v) {
        const float* d = depth_m.ptr<float>(v);
        const uint16_t* id = instances ? instances->ptr<uint16_t>(v) : nullptr;
        for (int u = x0; u < x1; ++u) {
            if (d[u] > 0 && (id == nullptr || id[u] == instance_id)) values.push_back(d[u]);
        }
    }
    return Median(values);
}

float NormaliseDepth(float depth_m, std::optional<double> reference_m, const CropConfig& config) {
    if (!(depth_m > 0) || !reference_m) return 0.0f;
    const double value = (depth_m - *reference_m) / config.depth_scale_m;
    return static_cast<float>(std::clamp(value, -config.depth_clamp, config.depth_clamp));
}

cv::Mat MakeCrop(const cv::Mat& bgr8, const cv::Mat& depth_m, std::optional<double> reference_m,
                 const CropWindow& window, const ModelConfig& config) {
    BERRYSYNTH_CHECK(bgr8.type() == CV_8UC3 && window.side_px > 0);
    const bool rgbd = config.modality == Modality::kRgbd;
    BERRYSYNTH_CHECK(!rgbd || (depth_m.type() == CV_32FC1 && depth_m.size() == bgr8.size()));
    const int n = config.crop.input_size_px;
    const double step = window.side_px / n;  // source pixels per output pixel

    // Separate buffers: vector(3, Mat) would share one, and split() would write into it thrice.
    std::vector<cv::Mat> channels;
    for (int k = 0; k < 3; ++k) channels.push_back(cv::Mat::zeros(n, n, CV_32F));
    cv::Mat depth_channel = cv::Mat::zeros(n, n, CV_32F);
    // The warp reads only this part of the image: the window plus two pixels for interpolation.
    const int x0 = std::max(0, static_cast<int>(std::floor(window.left_u - 2)));
    const int y0 = std::max(0, static_cast<int>(std::floor(window.top_v - 2)));
    const int x1 =
        std::min(bgr8.cols, static_cast<int>(std::ceil(window.left_u + window.side_px + 2)));
    const int y1 =
        std::min(bgr8.rows, static_cast<int>(std::ceil(window.top_v + window.side_px + 2)));
    if (x1 > x0 && y1 > y0) {
        const cv::Rect roi(x0, y0, x1 - x0, y1 - y0);
        // Output pixel (j, i) reads source (step * j + offset_u, step * i + offset_v) of the roi.
        const cv::Matx23d dst_to_src(step, 0, window.left_u + 0.5 * step - x0,  //
                                     0, step, window.top_v + 0.5 * step - y0);
        cv::Mat colour;
        bgr8(roi).convertTo(colour, CV_32FC3, 1.0 / (255 * kColourStd), -kColourMean / kColourStd);
        if (step > 1) {  // anti-aliasing before shrinking
            const double sigma = (step - 1) / 2;
            cv::GaussianBlur(colour, colour, cv::Size(), sigma, sigma, cv::BORDER_REPLICATE);
        }
        cv::Mat warped;
        cv::warpAffine(colour, warped, dst_to_src, cv::Size(n, n),
                       cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT, cv::Scalar());
        cv::split(warped, channels);
        if (rgbd) {
            cv::Mat d(roi.size(), CV_32F);
            for (int v = 0; v < roi.height; ++v) {
                const float* in = depth_m.ptr<float>(y0 + v) + x0;
                float* out = d.ptr<float>(v);
                for (int u = 0; u < roi.width; ++u)
                    out[u] = NormaliseDepth(in[u], reference_m, config.crop);
            }
            // Nearest: interpolating would blend holes (0) into valid depth.
            cv::warpAffine(d, depth_channel, dst_to_src, cv::Size(n, n),
                           cv::INTER_NEAREST | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT,
                           cv::Scalar());
        }
    }
    if (rgbd) channels.push_back(depth_channel);
    cv::Mat crop;
    cv::merge(channels, crop);
    return crop;
}

cv::Mat MakeMaskCrop(const cv::Mat& instances, int instance_id, const CropWindow& window,
                     int input_size_px) {
    BERRYSYNTH_CHECK(instances.type() == CV_16UC1 && input_size_px >= 1);
    cv::Mat mask;
    cv::compare(instances, cv::Scalar(instance_id), mask, cv::CMP_EQ);  // 255 where equal
    const double step = window.side_px / input_size_px;
    const cv::Matx23d dst_to_src(step, 0, window.left_u + 0.5 * step, 0, step,
                                 window.top_v + 0.5 * step);
    cv::Mat out;
    cv::warpAffine(mask, out, dst_to_src, cv::Size(input_size_px, input_size_px),
                   cv::INTER_NEAREST | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT, cv::Scalar());
    return out / 255;
}

cv::Mat CropToBgr8(const cv::Mat& crop) {
    BERRYSYNTH_CHECK(crop.depth() == CV_32F && crop.channels() >= 3);
    std::vector<cv::Mat> channels;
    cv::split(crop, channels);
    channels.resize(3);
    cv::Mat bgr, out;
    cv::merge(channels, bgr);
    bgr.convertTo(out, CV_8UC3, 255 * kColourStd, 255 * kColourMean);
    return out;
}

Eigen::Matrix3d RayFromCamera(const scene::CameraIntrinsics& camera, const Eigen::Vector2d& uv) {
    const Eigen::Vector3d ray = camera.Unproject(uv).normalized();
    return Eigen::Quaterniond::FromTwoVectors(ray, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

}  // namespace berrysynth::estimator
