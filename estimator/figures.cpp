#include "estimator/figures.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "estimator/angle_metrics.h"
#include "estimator/crop.h"
#include "scene/error.h"

namespace berrysynth::estimator {
namespace {

const cv::Scalar kBlack(0, 0, 0), kWhite(255, 255, 255), kGrey(128, 128, 128);
const cv::Scalar kTrue(40, 170, 40), kPredicted(40, 40, 230);  // BGR green, red
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

void Text(cv::Mat& image, const std::string& text, cv::Point at, double scale = 0.45,
          cv::Scalar colour = kBlack, bool centred = false) {
    int baseline = 0;
    const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
    if (centred) at.x -= size.width / 2;
    cv::putText(image, text, at, kFont, scale, colour, 1, cv::LINE_AA);
}

std::string Format(double value, int decimals) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
    return buf;
}

// Error in degrees to a colour of OpenCV's turbo map, saturating at `max_deg`.
cv::Scalar ErrorColour(double error_deg, double max_deg) {
    static const cv::Mat lut = [] {
        cv::Mat ramp(1, 256, CV_8UC1);
        for (int i = 0; i < 256; ++i) ramp.at<uint8_t>(i) = static_cast<uint8_t>(i);
        cv::Mat coloured;
        cv::applyColorMap(ramp, coloured, cv::COLORMAP_TURBO);
        return coloured;
    }();
    const int i = std::clamp(static_cast<int>(std::lround(255 * error_deg / max_deg)), 0, 255);
    const cv::Vec3b c = lut.at<cv::Vec3b>(0, i);
    return cv::Scalar(c[0], c[1], c[2]);
}

}  // namespace

cv::Mat ErrorHistogram(const std::vector<double>& errors_deg, const std::string& title) {
    const int width = 900, height = 480, left = 70, right = 30, top = 50, bottom = 60;
    cv::Mat image(height, width, CV_8UC3, kWhite);
    Text(image, title, {width / 2, 28}, 0.6, kBlack, true);
    const double max_error =
        errors_deg.empty() ? 0 : *std::max_element(errors_deg.begin(), errors_deg.end());
    const double bin_deg = 5;
    const double range_deg = std::clamp(std::ceil(max_error / 30) * 30, 60.0, 180.0);
    const int bins = static_cast<int>(range_deg / bin_deg);
    std::vector<int> counts(bins, 0);
    for (double e : errors_deg) ++counts[std::clamp(static_cast<int>(e / bin_deg), 0, bins - 1)];
    const int peak = std::max(1, *std::max_element(counts.begin(), counts.end()));
    const int plot_w = width - left - right, plot_h = height - top - bottom;
    const auto x_of = [&](double deg) {
        return left + static_cast<int>(std::lround(deg / range_deg * plot_w));
    };
    const auto y_of = [&](double count) {
        return top + plot_h - static_cast<int>(std::lround(count / peak * plot_h));
    };
    // Count ticks at a round step.
    const int step = std::max(
        1, static_cast<int>(std::pow(10, std::floor(std::log10(peak)))) / (peak < 20 ? 1 : 2));
    for (int c = 0; c <= peak; c += step) {
        cv::line(image, {left, y_of(c)}, {left + plot_w, y_of(c)}, cv::Scalar(230, 230, 230));
        Text(image, std::to_string(c), {left - 40, y_of(c) + 5});
    }
    for (int b = 0; b < bins; ++b) {
        if (counts[b] == 0) continue;
        cv::rectangle(image, cv::Point(x_of(b * bin_deg) + 1, y_of(counts[b])),
                      cv::Point(x_of((b + 1) * bin_deg) - 1, y_of(0)), cv::Scalar(180, 120, 50),
                      cv::FILLED);
    }
    cv::line(image, {left, top + plot_h}, {left + plot_w, top + plot_h}, kBlack);
    cv::line(image, {left, top}, {left, top + plot_h}, kBlack);
    for (double d = 0; d <= range_deg + 1e-9; d += 10) {
        cv::line(image, {x_of(d), top + plot_h}, {x_of(d), top + plot_h + 5}, kBlack);
        if (static_cast<int>(d) % (range_deg > 90 ? 20 : 10) == 0)
            Text(image, Format(d, 0), {x_of(d), top + plot_h + 22}, 0.45, kBlack, true);
    }
    Text(image, "angular error (deg), 5-degree bins", {left + plot_w / 2, height - 12}, 0.5, kBlack,
         true);
    Text(image, "fruit", {8, top - 10});
    if (!errors_deg.empty()) {
        const ErrorSummary s = Summarise(errors_deg);
        const cv::Scalar mean_colour(40, 40, 220), median_colour(40, 150, 40);
        cv::line(image, {x_of(s.mean_deg), top}, {x_of(s.mean_deg), top + plot_h}, mean_colour, 2);
        cv::line(image, {x_of(s.median_deg), top}, {x_of(s.median_deg), top + plot_h},
                 median_colour, 2);
        const int lx = left + plot_w - 230;
        Text(image, "n = " + std::to_string(s.n), {lx, top + 15});
        Text(image, "mean " + Format(s.mean_deg, 1) + " deg", {lx, top + 35}, 0.45, mean_colour);
        Text(image, "median " + Format(s.median_deg, 1) + " deg", {lx, top + 55}, 0.45,
             median_colour);
        Text(image, "p90 " + Format(s.p90_deg, 1) + " deg", {lx, top + 75});
        Text(image,
             "<10 deg " + Format(100 * s.acc_10deg, 0) + " %,  <20 deg " +
                 Format(100 * s.acc_20deg, 0) + " %",
             {lx, top + 95});
    }
    return image;
}

cv::Mat ErrorMap(const std::vector<Sample>& samples, const std::vector<double>& errors_deg,
                 const Coverage& coverage, const std::string& title) {
    BERRYSYNTH_CHECK(samples.size() == errors_deg.size());
    const int cell = 22, left = 70, top = 50, right = 130, bottom = 70;
    const int plot_w = cell * Coverage::kAzimuthBins, plot_h = cell * Coverage::kElevationBins;
    const int width = left + plot_w + right, height = top + plot_h + bottom;
    cv::Mat image(height, width, CV_8UC3, kWhite);
    Text(image, title, {left + plot_w / 2, 28}, 0.6, kBlack, true);
    const auto x_of = [&](double az) {
        return left + static_cast<int>(std::lround((az + 180) / 360 * plot_w));
    };
    const auto y_of = [&](double el) {
        return top + static_cast<int>(std::lround((90 - el) / 180 * plot_h));
    };

    const int64_t max_count =
        std::max<int64_t>(1, *std::max_element(coverage.counts.begin(), coverage.counts.end()));
    for (int e = 0; e < Coverage::kElevationBins; ++e) {
        for (int a = 0; a < Coverage::kAzimuthBins; ++a) {
            const int64_t c = coverage.Count(a, e);
            const double shade = c == 0 ? 0
                                        : 0.15 + 0.85 * std::log1p(static_cast<double>(c)) /
                                                     std::log1p(static_cast<double>(max_count));
            const int grey = static_cast<int>(std::lround(255 - 170 * shade));
            // Row e covers elevations [e * 10 - 90, e * 10 - 80): higher elevations are drawn
            // higher.
            const cv::Rect r(left + a * cell, top + (Coverage::kElevationBins - 1 - e) * cell, cell,
                             cell);
            cv::rectangle(image, r, cv::Scalar(grey, grey, grey), cv::FILLED);
        }
    }
    cv::rectangle(image, cv::Rect(left, top, plot_w, plot_h), kBlack);
    for (int az = -180; az <= 180; az += 45) {
        cv::line(image, {x_of(az), top + plot_h}, {x_of(az), top + plot_h + 5}, kBlack);
        Text(image, std::to_string(az), {x_of(az), top + plot_h + 20}, 0.42, kBlack, true);
    }
    for (int el = -90; el <= 90; el += 30) {
        cv::line(image, {left - 5, y_of(el)}, {left, y_of(el)}, kBlack);
        Text(image, std::to_string(el), {left - 40, y_of(el) + 5}, 0.42);
    }
    Text(image, "azimuth (deg): 0 tip at camera, 90 right, 180 away",
         {left + plot_w / 2, top + plot_h + 42}, 0.45, kBlack, true);
    Text(image, "elevation (deg)", {4, top - 12}, 0.45);
    Text(image,
         "grey: training samples per 10-degree cell (white: none, darkest: " +
             std::to_string(max_count) + ")",
         {left, height - 10}, 0.42, kGrey);

    const double max_deg = 60;
    // Worst drawn last so that they are not hidden under good ones.
    std::vector<size_t> order(samples.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](size_t a, size_t b) { return errors_deg[a] < errors_deg[b]; });
    for (size_t i : order) {
        const cv::Point p(x_of(samples[i].azimuth_deg), y_of(samples[i].elevation_deg));
        cv::circle(image, p, 5, ErrorColour(errors_deg[i], max_deg), cv::FILLED, cv::LINE_AA);
        cv::circle(image, p, 5, kBlack, 1, cv::LINE_AA);
    }
    // Colour bar.
    const int bx = left + plot_w + 30, bw = 20;
    for (int y = 0; y < plot_h; ++y) {
        const double deg = max_deg * (1 - static_cast<double>(y) / plot_h);
        cv::line(image, {bx, top + y}, {bx + bw, top + y}, ErrorColour(deg, max_deg));
    }
    cv::rectangle(image, cv::Rect(bx, top, bw, plot_h), kBlack);
    for (int d = 0; d <= 60; d += 10) {
        const int y = top + static_cast<int>(std::lround((1 - d / max_deg) * plot_h));
        Text(image, std::to_string(d) + (d == 60 ? "+" : ""), {bx + bw + 6, y + 5}, 0.42);
    }
    Text(image, "error", {bx - 4, top - 12}, 0.45);
    return image;
}

cv::Mat BestWorstSheet(const SampleSet& set, const std::vector<Eigen::Vector3d>& predicted,
                       const std::vector<double>& errors_deg, int count) {
    BERRYSYNTH_CHECK(predicted.size() == set.samples.size() &&
                     errors_deg.size() == set.samples.size());
    const int n = static_cast<int>(set.samples.size());
    count = std::min(count, std::max(1, n / 2));
    const int tile = 150, columns = std::min(count, 8), pad = 6, header = 28;
    const int rows_per_group = (count + columns - 1) / columns;
    const int width = columns * (tile + pad) + pad;
    const int height = 2 * (header + rows_per_group * (tile + pad)) + 40;
    cv::Mat sheet(height, width, CV_8UC3, kWhite);
    std::vector<size_t> order(set.samples.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return errors_deg[a] < errors_deg[b]; });

    int y = 0;
    for (int group = 0; group < 2; ++group) {
        Text(sheet, group == 0 ? "best " + std::to_string(count) : "worst " + std::to_string(count),
             {pad, y + 20}, 0.6);
        y += header;
        for (int k = 0; k < count && k < n; ++k) {
            const size_t i = group == 0 ? order[k] : order[n - 1 - k];
            const int x0 = pad + (k % columns) * (tile + pad),
                      y0 = y + (k / columns) * (tile + pad);
            cv::Mat crop;
            cv::resize(CropToBgr8(set.CropImage(i)), crop, cv::Size(tile, tile), 0, 0,
                       cv::INTER_LINEAR);
            crop.copyTo(sheet(cv::Rect(x0, y0, tile, tile)));
            const cv::Point centre(x0 + tile / 2, y0 + tile / 2);
            // The crop shows the berry as seen along its ray: draw both vectors in that frame.
            const Eigen::Matrix3d& r = set.samples[i].ray_from_camera;
            const auto draw = [&](const Eigen::Vector3d& v_cam, cv::Scalar colour) {
                const Eigen::Vector3d v = r * v_cam;
                const double length = 0.42 * tile;
                const cv::Point head(centre.x + static_cast<int>(std::lround(length * v.x())),
                                     centre.y + static_cast<int>(std::lround(length * v.y())));
                if ((head - centre).dot(head - centre) > 9)
                    cv::arrowedLine(sheet, centre, head, colour, 2, cv::LINE_AA, 0, 0.25);
                cv::circle(sheet, head, 4, colour, v.z() < 0 ? cv::FILLED : 1, cv::LINE_AA);
            };
            draw(set.samples[i].stem_to_tip, kTrue);
            draw(predicted[i], kPredicted);
            cv::rectangle(sheet, cv::Rect(x0, y0 + tile - 18, 70, 18), kBlack, cv::FILLED);
            Text(sheet, Format(errors_deg[i], 1) + " deg", {x0 + 3, y0 + tile - 5}, 0.42, kWhite);
        }
        y += rows_per_group * (tile + pad);
    }
    Text(sheet, "green: true, red: predicted stem-to-tip (filled head: tip towards the camera)",
         {pad, height - 14}, 0.45);
    return sheet;
}

void WritePng(const std::string& path, const cv::Mat& image) {
    bool ok = false;
    try {
        ok = cv::imwrite(path, image);
    } catch (const cv::Exception& e) {
        ThrowIo(path + ": cannot write the image: " + e.what());
    }
    if (!ok) ThrowIo(path + ": cannot write the image");
}

}  // namespace berrysynth::estimator
