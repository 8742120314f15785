#include "exporters/analysis/stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "exporters/dataset_writer.h"
#include "exporters/png_encoder.h"
#include "scene/error.h"
#include "scene/frame.h"

namespace berrysynth::analysis {
namespace fs = std::filesystem;
namespace {

using Json = nlohmann::ordered_json;

constexpr double kPi = 3.14159265358979323846;

// ---- Small plotting kit on OpenCV's imgproc: enough for bar charts and one heat map. ----------

const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kMutedInk(110, 110, 110);
const cv::Scalar kGridColor(228, 228, 228);
const cv::Scalar kEmptyCell(222, 222, 222);
// matplotlib's tab:blue and tab:orange (BGR): familiar to anyone who reads plots.
const std::array<cv::Scalar, 2> kSeriesColors = {cv::Scalar(180, 119, 31),
                                                 cv::Scalar(14, 127, 255)};
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTickScale = 0.45;
constexpr double kLabelScale = 0.55;
constexpr double kTitleScale = 0.7;

enum class HAlign { kLeft, kCenter, kRight };

cv::Size TextSize(const std::string& s, double scale, int thickness = 1) {
    int baseline = 0;
    return cv::getTextSize(s, kFont, scale, thickness, &baseline);
}

// Draws `s` with its vertical centre at y and its left edge, centre or right edge at x.
void Text(cv::Mat& img, const std::string& s, cv::Point at, double scale, HAlign h,
          const cv::Scalar& color = kInk, int thickness = 1) {
    const cv::Size size = TextSize(s, scale, thickness);
    int x = at.x;
    if (h == HAlign::kCenter) x -= size.width / 2;
    if (h == HAlign::kRight) x -= size.width;
    cv::putText(img, s, {x, at.y + size.height / 2}, kFont, scale, color, thickness, cv::LINE_AA);
}

// Text turned 90 degrees counter-clockwise (for y-axis labels), centred on `at`.
void VerticalText(cv::Mat& img, const std::string& s, cv::Point at, double scale) {
    int baseline = 0;
    const cv::Size size = cv::getTextSize(s, kFont, scale, 1, &baseline);
    cv::Mat strip(size.height + baseline + 4, size.width + 4, CV_8UC3, kWhite);
    cv::putText(strip, s, {2, size.height + 2}, kFont, scale, kInk, 1, cv::LINE_AA);
    cv::Mat turned;
    cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
    cv::Rect where(at.x - turned.cols / 2, at.y - turned.rows / 2, turned.cols, turned.rows);
    where &= cv::Rect(0, 0, img.cols, img.rows);
    // Dark text on white: the minimum keeps whatever is already drawn beneath.
    cv::Mat target = img(where);
    cv::min(target, turned(cv::Rect(0, 0, where.width, where.height)), target);
}

// 1, 2 or 5 times a power of ten, the smallest such step that gives at most `max_steps` steps.
double NiceStep(double range, int max_steps) {
    if (!(range > 0)) return 1;
    const double raw = range / max_steps;
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0}) {
        if (m * magnitude >= raw * (1 - 1e-9)) return m * magnitude;
    }
    return 10 * magnitude;
}

std::vector<double> Ticks(double lo, double hi, double step) {
    std::vector<double> ticks;
    const double first = std::ceil(lo / step - 1e-9) * step;
    for (int i = 0;; ++i) {
        const double v = first + i * step;
        if (v > hi + 1e-9 * step) break;
        ticks.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
    }
    return ticks;
}

std::string Format(double v, int decimals) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    std::string s = buf;
    if (s.find_first_not_of("-0.") == std::string::npos) s = s.substr(s[0] == '-' ? 1 : 0);
    return s;
}

// The decimals a tick step needs: 0.05 -> 2, 5 -> 0.
int DecimalsFor(double step) {
    return std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
}

std::string Count(int64_t n) { return std::to_string(n); }

struct Axes {
    cv::Rect area;  // plot area, pixels
    double x0 = 0, x1 = 1, y0 = 0, y1 = 1;

    double X(double x) const { return area.x + (x - x0) / (x1 - x0) * area.width; }
    double Y(double y) const { return area.y + area.height - (y - y0) / (y1 - y0) * area.height; }
};

struct Figure {
    cv::Mat image;
    Axes axes;
};

// A white figure with a title, an optional subtitle and a plot area inset by the margins.
Figure NewFigure(cv::Size size, const std::string& title, const std::string& subtitle,
                 int right_margin = 30) {
    Figure f;
    f.image = cv::Mat(size, CV_8UC3, kWhite);
    Text(f.image, title, {size.width / 2, 22}, kTitleScale, HAlign::kCenter, kInk, 2);
    if (!subtitle.empty())
        Text(f.image, subtitle, {size.width / 2, 48}, kTickScale, HAlign::kCenter, kMutedInk);
    constexpr int kLeft = 86, kTop = 68, kBottom = 70;
    f.axes.area =
        cv::Rect(kLeft, kTop, size.width - kLeft - right_margin, size.height - kTop - kBottom);
    return f;
}

void NoData(Figure& f) {
    Text(f.image, "no data",
         {f.axes.area.x + f.axes.area.width / 2, f.axes.area.y + f.axes.area.height / 2},
         kLabelScale * 1.4, HAlign::kCenter, kMutedInk, 2);
}

// Y grid, ticks and labels for a count axis starting at 0; returns the tick step.
void CountAxis(Figure& f, int64_t max_count, const std::string& label) {
    const double step = std::max(1.0, NiceStep(std::max<double>(max_count, 1), 6));
    f.axes.y0 = 0;
    f.axes.y1 = std::max<double>(max_count, 1) * 1.1;
    for (double t : Ticks(0, f.axes.y1, step)) {
        const int y = static_cast<int>(std::lround(f.axes.Y(t)));
        cv::line(f.image, {f.axes.area.x, y}, {f.axes.area.br().x, y}, kGridColor, 1);
        cv::line(f.image, {f.axes.area.x - 5, y}, {f.axes.area.x, y}, kInk, 1);
        Text(f.image, Format(t, 0), {f.axes.area.x - 8, y}, kTickScale, HAlign::kRight);
    }
    VerticalText(f.image, label, {22, f.axes.area.y + f.axes.area.height / 2}, kLabelScale);
}

void XLabel(Figure& f, const std::string& label) {
    Text(f.image, label, {f.axes.area.x + f.axes.area.width / 2, f.axes.area.br().y + 48},
         kLabelScale, HAlign::kCenter);
}

void XTick(Figure& f, double x, const std::string& label) {
    const int px = static_cast<int>(std::lround(f.axes.X(x)));
    const int y = f.axes.area.br().y;
    cv::line(f.image, {px, y}, {px, y + 5}, kInk, 1);
    Text(f.image, label, {px, y + 18}, kTickScale, HAlign::kCenter);
}

void AxisLines(Figure& f) {
    const cv::Rect& a = f.axes.area;
    cv::line(f.image, {a.x, a.br().y}, {a.br().x, a.br().y}, kInk, 1);
    cv::line(f.image, {a.x, a.y}, {a.x, a.br().y}, kInk, 1);
}

void Bar(Figure& f, double x_left, double x_right, int64_t count, const cv::Scalar& color) {
    if (count <= 0) return;
    const cv::Point top_left(static_cast<int>(std::lround(f.axes.X(x_left))),
                             static_cast<int>(std::lround(f.axes.Y(count))));
    const cv::Point bottom_right(static_cast<int>(std::lround(f.axes.X(x_right))) - 1,
                                 f.axes.area.br().y - 1);
    cv::rectangle(f.image, top_left, bottom_right, color, cv::FILLED);
}

// The count printed above a bar, when bars are wide enough to carry it.
void BarValue(Figure& f, double x_centre, int64_t count) {
    Text(f.image, Count(count),
         {static_cast<int>(std::lround(f.axes.X(x_centre))),
          static_cast<int>(std::lround(f.axes.Y(count))) - 10},
         kTickScale * 0.9, HAlign::kCenter, kMutedInk);
}

void Legend(Figure& f, const std::vector<std::string>& names) {
    int y = f.axes.area.y + 14;
    for (size_t i = 0; i < names.size(); ++i, y += 22) {
        const int x = f.axes.area.br().x - 150;
        cv::rectangle(f.image, {x, y - 7}, {x + 22, y + 7}, kSeriesColors[i % kSeriesColors.size()],
                      cv::FILLED);
        Text(f.image, names[i], {x + 30, y}, kTickScale, HAlign::kLeft);
    }
}

std::string SummaryLine(const std::string& unit, const std::vector<double>& values, int decimals) {
    const Summary s = Summary::Of(values);
    if (s.n == 0) return "";
    return "n = " + Count(s.n) + "   min " + Format(s.min, decimals) + "   median " +
           Format(s.median, decimals) + "   mean " + Format(s.mean, decimals) + "   max " +
           Format(s.max, decimals) + (unit.empty() ? "" : " " + unit);
}

std::string SizeLine(const DatasetStats& s) {
    if (s.length_mm.empty()) return "";
    const Summary l = Summary::Of(s.length_mm), w = Summary::Of(s.width_mm);
    return "n = " + Count(l.n) + "   length: median " + Format(l.median, 1) + ", " +
           Format(l.min, 1) + " to " + Format(l.max, 1) + " mm   width: median " +
           Format(w.median, 1) + ", " + Format(w.min, 1) + " to " + Format(w.max, 1) + " mm";
}

// Histograms drawn as bars over their numeric bin edges; several series share the bins and
// split each bin side by side.
cv::Mat HistogramPlot(const std::string& title, const std::string& subtitle,
                      const std::string& x_label,
                      const std::vector<std::pair<std::string, const Histogram*>>& series) {
    Figure f = NewFigure({900, 480}, title, subtitle);
    const Histogram& first = *series.front().second;
    int64_t max_count = 0;
    for (const auto& [name, h] : series) {
        BERRYSYNTH_CHECK(h->counts.size() == first.counts.size() && h->lo == first.lo);
        for (int64_t c : h->counts) max_count = std::max(max_count, c);
    }
    CountAxis(f, max_count, "fruit");
    if (first.counts.empty() || max_count == 0) {
        AxisLines(f);
        NoData(f);
        XLabel(f, x_label);
        return f.image;
    }
    f.axes.x0 = first.lo;
    f.axes.x1 = first.Hi();
    const int n_series = static_cast<int>(series.size());
    for (size_t i = 0; i < first.counts.size(); ++i) {
        const double left = first.Edge(static_cast<int>(i));
        // A hair of white between neighbouring bins keeps them countable.
        const double gap = first.bin_width * 0.06;
        const double width = (first.bin_width - 2 * gap) / n_series;
        for (int s = 0; s < n_series; ++s) {
            Bar(f, left + gap + s * width, left + gap + (s + 1) * width,
                series[s].second->counts[i], kSeriesColors[s % 2]);
        }
    }
    const double step = NiceStep(f.axes.x1 - f.axes.x0, 10);
    for (double t : Ticks(f.axes.x0, f.axes.x1, step)) XTick(f, t, Format(t, DecimalsFor(step)));
    AxisLines(f);
    XLabel(f, x_label);
    if (n_series > 1) {
        std::vector<std::string> names;
        for (const auto& s : series) names.push_back(s.first);
        Legend(f, names);
    }
    return f.image;
}

// One bar per named category, the count written above each.
cv::Mat CategoryPlot(const std::string& title, const std::string& subtitle,
                     const std::string& x_label, const std::string& y_label,
                     const std::vector<std::pair<std::string, int64_t>>& bars) {
    const int width = std::clamp(160 + 110 * static_cast<int>(bars.size()), 640, 1400);
    Figure f = NewFigure({width, 440}, title, subtitle);
    int64_t max_count = 0;
    for (const auto& b : bars) max_count = std::max(max_count, b.second);
    CountAxis(f, max_count, y_label);
    if (bars.empty()) {
        AxisLines(f);
        NoData(f);
        XLabel(f, x_label);
        return f.image;
    }
    f.axes.x0 = 0;
    f.axes.x1 = static_cast<double>(bars.size());
    const double slot_px = f.axes.area.width / f.axes.x1;
    for (size_t i = 0; i < bars.size(); ++i) {
        // Bars no wider than 120 px: one category must not look like a filled box.
        const double half = std::min(0.3, 60 / slot_px);
        Bar(f, i + 0.5 - half, i + 0.5 + half, bars[i].second, kSeriesColors[0]);
        BarValue(f, i + 0.5, bars[i].second);
        std::string label = bars[i].first;
        double scale = kTickScale;
        while (TextSize(label, scale).width > slot_px - 6 && scale > 0.32) scale -= 0.02;
        while (TextSize(label, scale).width > slot_px - 6 && label.size() > 4)
            label = label.substr(0, label.size() - 4) + "..";
        const int px = static_cast<int>(std::lround(f.axes.X(i + 0.5)));
        Text(f.image, label, {px, f.axes.area.br().y + 18}, scale, HAlign::kCenter);
    }
    AxisLines(f);
    XLabel(f, x_label);
    return f.image;
}

cv::Mat FruitPerImagePlot(const DatasetStats& s) {
    int64_t max_count = 0;
    for (int64_t c : s.images_by_fruit_count) max_count = std::max(max_count, c);
    const double mean = s.images > 0 ? static_cast<double>(s.fruit) / s.images : 0;
    Figure f = NewFigure(
        {900, 440}, "Fruit per image",
        s.images > 0 ? Count(s.images) + " images, mean " + Format(mean, 2) + " fruit per image"
                     : "");
    CountAxis(f, max_count, "images");
    if (s.images == 0) {
        AxisLines(f);
        NoData(f);
        XLabel(f, "fruit annotated in the image");
        return f.image;
    }
    const int n = static_cast<int>(s.images_by_fruit_count.size());
    f.axes.x0 = -0.5;
    f.axes.x1 = n - 0.5;
    const double step = std::max(1.0, NiceStep(n, 20));
    for (int k = 0; k < n; ++k) {
        Bar(f, k - 0.4, k + 0.4, s.images_by_fruit_count[k], kSeriesColors[0]);
        if (n <= 30 && s.images_by_fruit_count[k] > 0) BarValue(f, k, s.images_by_fruit_count[k]);
    }
    for (double t : Ticks(0, n - 1, step)) XTick(f, t, Format(t, 0));
    AxisLines(f);
    XLabel(f, "fruit annotated in the image");
    return f.image;
}

cv::Mat CoveragePlot(const DatasetStats& s) {
    const CoverageMap& m = s.coverage;
    constexpr int kCell = 26;
    constexpr int kBarWidth = 22;
    const int plot_w = CoverageMap::kAzimuthBins * kCell,
              plot_h = CoverageMap::kElevationBins * kCell;
    const std::string subtitle = Count(m.Total()) + " fruit; " + Count(m.OccupiedBins()) + " of " +
                                 Count(CoverageMap::kAzimuthBins * CoverageMap::kElevationBins) +
                                 " bins occupied, " + Format(100 * m.OccupiedSphereFraction(), 1) +
                                 " % of the sphere of directions";
    Figure f = NewFigure({86 + plot_w + 150, 68 + plot_h + 100},
                         "Orientation coverage: stem-to-tip azimuth x elevation", subtitle, 150);
    f.axes.area = cv::Rect(86, 68, plot_w, plot_h);
    f.axes.x0 = -180;
    f.axes.x1 = 180;
    f.axes.y0 = -90;
    f.axes.y1 = 90;
    const int64_t max_count = m.Max();

    // Count -> colour index: linear, so equal colours mean equal counts; empty cells stay grey
    // so that one sample is told apart from none.
    cv::Mat index(1, 256, CV_8UC1);
    for (int i = 0; i < 256; ++i) index.at<uint8_t>(0, i) = static_cast<uint8_t>(i);
    cv::Mat palette;
    cv::applyColorMap(index, palette, cv::COLORMAP_VIRIDIS);
    auto color_of = [&](double t) {
        const cv::Vec3b c =
            palette.at<cv::Vec3b>(0, std::clamp(static_cast<int>(std::lround(t * 255)), 0, 255));
        return cv::Scalar(c[0], c[1], c[2]);
    };
    for (int e = 0; e < CoverageMap::kElevationBins; ++e) {
        for (int a = 0; a < CoverageMap::kAzimuthBins; ++a) {
            const int64_t c = m.At(e, a);
            // Elevation grows upwards: bin 0 ([-90, -80)) is the bottom row.
            const cv::Rect cell(f.axes.area.x + a * kCell,
                                f.axes.area.y + (CoverageMap::kElevationBins - 1 - e) * kCell,
                                kCell, kCell);
            cv::rectangle(f.image, cell,
                          c > 0 ? color_of(static_cast<double>(c) / max_count) : kEmptyCell,
                          cv::FILLED);
        }
    }
    // Thin white lines every 30 degrees, where the ticks are, to read cells off the axes.
    for (int az = -150; az < 180; az += 30) {
        const int x = static_cast<int>(std::lround(f.axes.X(az)));
        cv::line(f.image, {x, f.axes.area.y}, {x, f.axes.area.br().y - 1}, kWhite, 1);
    }
    for (int el = -60; el < 90; el += 30) {
        const int y = static_cast<int>(std::lround(f.axes.Y(el)));
        cv::line(f.image, {f.axes.area.x, y}, {f.axes.area.br().x - 1, y}, kWhite, 1);
    }
    cv::rectangle(f.image, f.axes.area, kInk, 1);
    for (int az = -180; az <= 180; az += 30) XTick(f, az, Format(az, 0));
    for (int el = -90; el <= 90; el += 30) {
        const int y = static_cast<int>(std::lround(f.axes.Y(el)));
        cv::line(f.image, {f.axes.area.x - 5, y}, {f.axes.area.x, y}, kInk, 1);
        Text(f.image, Format(el, 0), {f.axes.area.x - 8, y}, kTickScale, HAlign::kRight);
    }
    XLabel(f, "azimuth (deg): 0 tip toward the camera, +90 tip to the image's right, 180 tip away");
    VerticalText(f.image, "elevation (deg): +90 tip up in the image",
                 {22, f.axes.area.y + f.axes.area.height / 2}, kLabelScale);
    if (max_count == 0) NoData(f);

    // Colour bar: counts per bin, 0 to the largest bin.
    const cv::Rect bar(f.axes.area.br().x + 24, f.axes.area.y, kBarWidth, plot_h);
    for (int y = 0; y < bar.height; ++y) {
        const double t = 1.0 - static_cast<double>(y) / (bar.height - 1);
        cv::line(f.image, {bar.x, bar.y + y}, {bar.br().x - 1, bar.y + y}, color_of(t), 1);
    }
    cv::rectangle(f.image, bar, kInk, 1);
    const double top = std::max<int64_t>(max_count, 1);
    const double step = std::max(1.0, NiceStep(top, 6));
    std::vector<double> bar_ticks = Ticks(0, top, step);
    // The top of the bar is the fullest bin: label it unless a round tick sits right there.
    if (top - bar_ticks.back() > 0.35 * step) bar_ticks.push_back(top);
    for (double t : bar_ticks) {
        const int y = bar.br().y - 1 - static_cast<int>(std::lround(t / top * (bar.height - 1)));
        cv::line(f.image, {bar.br().x, y}, {bar.br().x + 4, y}, kInk, 1);
        Text(f.image, Format(t, 0), {bar.br().x + 8, y}, kTickScale, HAlign::kLeft);
    }
    VerticalText(f.image, "fruit per 10 x 10 deg bin", {bar.br().x + 80, bar.y + bar.height / 2},
                 kTickScale);
    const cv::Rect empty_key(bar.x, bar.br().y + 14, kBarWidth, 14);
    cv::rectangle(f.image, empty_key, kEmptyCell, cv::FILLED);
    cv::rectangle(f.image, empty_key, kInk, 1);
    Text(f.image, "empty", {empty_key.br().x + 6, empty_key.y + 7}, kTickScale, HAlign::kLeft);
    Text(f.image,
         "Bins near +/-90 deg elevation span less solid angle: directions uniform on the sphere "
         "give counts ~ cos(elevation).",
         {f.axes.area.x, f.image.rows - 14}, kTickScale * 0.9, HAlign::kLeft, kMutedInk);
    return f.image;
}

Json SummaryJson(const std::vector<double>& values) {
    const Summary s = Summary::Of(values);
    if (s.n == 0) return Json{{"n", 0}};
    return Json{{"n", s.n},       {"min", s.min}, {"p05", s.p05}, {"median", s.median},
                {"mean", s.mean}, {"p95", s.p95}, {"max", s.max}};
}

Json HistogramJson(const Histogram& h) {
    std::vector<double> edges;
    for (int i = 0; i <= static_cast<int>(h.counts.size()); ++i) edges.push_back(h.Edge(i));
    return Json{{"edges", edges}, {"counts", h.counts}, {"below", h.below}, {"above", h.above}};
}

}  // namespace

int64_t Histogram::Total() const {
    return std::accumulate(counts.begin(), counts.end(), int64_t{0});
}

void Histogram::Add(double value) {
    if (counts.empty() || value < lo) {
        ++below;
        return;
    }
    const double hi = Hi();
    if (value > hi) {
        ++above;
        return;
    }
    const int i = std::min(static_cast<int>(std::floor((value - lo) / bin_width)),
                           static_cast<int>(counts.size()) - 1);
    ++counts[i];
}

Histogram Histogram::Fixed(double lo, double hi, int bins) {
    BERRYSYNTH_CHECK(bins > 0 && hi > lo);
    Histogram h;
    h.lo = lo;
    h.bin_width = (hi - lo) / bins;
    h.counts.assign(bins, 0);
    return h;
}

Histogram Histogram::Auto(const std::vector<double>& values, int max_bins) {
    BERRYSYNTH_CHECK(max_bins > 0);
    Histogram h;
    if (values.empty()) return h;
    const auto [min_it, max_it] = std::minmax_element(values.begin(), values.end());
    const double min = *min_it, max = *max_it;
    double width = NiceStep(max - min, max_bins);
    if (max == min) width = NiceStep(std::max(std::abs(min), 1e-9), 10);
    // Grow the step until the bins starting at a multiple of it cover [min, max].
    for (;;) {
        h.lo = std::floor(min / width) * width;
        if (h.lo > min) h.lo -= width;  // min / width rounded up to a whole number
        const int bins = static_cast<int>(std::floor((max - h.lo) / width)) + 1;
        if (bins <= max_bins) {
            h.bin_width = width;
            h.counts.assign(bins, 0);
            break;
        }
        width = NiceStep(width * 1.5 * max_bins, max_bins);
    }
    for (double v : values) h.Add(v);
    return h;
}

Summary Summary::Of(std::vector<double> values) {
    Summary s;
    s.n = static_cast<int64_t>(values.size());
    if (values.empty()) return s;
    std::sort(values.begin(), values.end());
    // Linear interpolation between order statistics (numpy's default percentile).
    auto quantile = [&](double q) {
        const double at = q * (values.size() - 1);
        const size_t i = static_cast<size_t>(std::floor(at));
        const size_t j = std::min(i + 1, values.size() - 1);
        return values[i] + (at - i) * (values[j] - values[i]);
    };
    s.min = values.front();
    s.max = values.back();
    s.mean = std::accumulate(values.begin(), values.end(), 0.0) / values.size();
    s.median = quantile(0.5);
    s.p05 = quantile(0.05);
    s.p95 = quantile(0.95);
    return s;
}

void CoverageMap::Add(double azimuth_deg, double elevation_deg) {
    ++counts[scene::ElevationBin(elevation_deg) * kAzimuthBins + scene::AzimuthBin(azimuth_deg)];
}

int64_t CoverageMap::At(int elevation_bin, int azimuth_bin) const {
    BERRYSYNTH_CHECK(elevation_bin >= 0 && elevation_bin < kElevationBins);
    BERRYSYNTH_CHECK(azimuth_bin >= 0 && azimuth_bin < kAzimuthBins);
    return counts[elevation_bin * kAzimuthBins + azimuth_bin];
}

int64_t CoverageMap::Total() const {
    return std::accumulate(counts.begin(), counts.end(), int64_t{0});
}

int64_t CoverageMap::Max() const { return *std::max_element(counts.begin(), counts.end()); }

int CoverageMap::OccupiedBins() const {
    return static_cast<int>(
        std::count_if(counts.begin(), counts.end(), [](int64_t c) { return c > 0; }));
}

double CoverageMap::OccupiedSphereFraction() const {
    // A bin spans d_azimuth * (sin(el_hi) - sin(el_lo)) steradians of the unit sphere.
    const double d_azimuth = kBinDeg * kPi / 180;
    double solid_angle = 0;
    for (int e = 0; e < kElevationBins; ++e) {
        const double lo = (-90 + e * kBinDeg) * kPi / 180, hi = lo + kBinDeg * kPi / 180;
        for (int a = 0; a < kAzimuthBins; ++a) {
            if (At(e, a) > 0) solid_angle += d_azimuth * (std::sin(hi) - std::sin(lo));
        }
    }
    return solid_angle / (4 * kPi);
}

std::string CategoryName(int category_id) {
    // The categories annotations.json declares (DATASET.md version 2, scene::Category).
    if (category_id >= 1 && category_id <= scene::kCategoryCount) {
        return scene::CategoryName(static_cast<scene::Category>(category_id));
    }
    return "category " + std::to_string(category_id);
}

DatasetStats ComputeStats(const exporters::Dataset& dataset) {
    DatasetStats s;
    s.images = static_cast<int64_t>(dataset.frames.size());
    for (const exporters::FrameRecord& frame : dataset.frames) {
        size_t fruit_here = 0;
        for (const exporters::AnnotationRecord& a : frame.annotations) {
            ++s.annotations;
            ++s.annotations_per_category[a.category_id];
            if (!a.fruit) continue;
            const exporters::FruitLabel& f = *a.fruit;
            ++fruit_here;
            s.visib_fract.push_back(a.visib_fract);
            const auto& t = f.cam_t_m2c;
            s.distance_m.push_back(std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]) / 1000);
            s.length_mm.push_back(f.length_m * 1000);
            s.width_mm.push_back(f.width_m * 1000);
            for (const auto& [key, value] : f.labels) {
                if (key != "seed") ++s.fruit_labels[key][value];  // a seed per berry is no category
            }
            ++s.assets[f.asset];
            for (int k = 0; k < 2; ++k)
                ++s.keypoint_visibility[k][std::clamp(a.keypoints[k].visibility, 0, 2)];
            s.coverage.Add(f.azimuth_deg, f.elevation_deg);
        }
        if (s.images_by_fruit_count.size() <= fruit_here)
            s.images_by_fruit_count.resize(fruit_here + 1, 0);
        ++s.images_by_fruit_count[fruit_here];
        s.fruit += static_cast<int64_t>(fruit_here);
    }
    s.visib_fract_histogram = Histogram::Fixed(0, 1, 20);
    for (double v : s.visib_fract) s.visib_fract_histogram.Add(v);
    s.distance_histogram = Histogram::Auto(s.distance_m, 30);
    // Length and width share bins so that the size plot compares them bar by bar.
    std::vector<double> sizes = s.length_mm;
    sizes.insert(sizes.end(), s.width_mm.begin(), s.width_mm.end());
    const Histogram size_bins = Histogram::Auto(sizes, 30);
    s.length_histogram = s.width_histogram = size_bins;
    std::fill(s.length_histogram.counts.begin(), s.length_histogram.counts.end(), 0);
    std::fill(s.width_histogram.counts.begin(), s.width_histogram.counts.end(), 0);
    for (double v : s.length_mm) s.length_histogram.Add(v);
    for (double v : s.width_mm) s.width_histogram.Add(v);
    return s;
}

std::string StatsToJson(const DatasetStats& s) {
    Json categories = Json::array();
    for (const auto& [id, n] : s.annotations_per_category) {
        categories.push_back({{"id", id}, {"name", CategoryName(id)}, {"annotations", n}});
    }
    Json labels = Json::object();
    for (const auto& [key, values] : s.fruit_labels) {
        Json counts = Json::object();
        for (const auto& [value, n] : values) counts[value] = n;
        labels[key] = counts;
    }
    std::vector<std::pair<std::string, int64_t>> assets(s.assets.begin(), s.assets.end());
    std::stable_sort(assets.begin(), assets.end(),
                     [](const auto& a, const auto& b) { return a.second > b.second; });
    Json top_assets = Json::array();
    for (size_t i = 0; i < std::min<size_t>(assets.size(), 20); ++i) {
        top_assets.push_back({{"asset", assets[i].first}, {"fruit", assets[i].second}});
    }
    Json keypoints = Json::object();
    const auto names = scene::KeypointNames(scene::Category::kFruit);
    for (int k = 0; k < 2; ++k) {
        keypoints[names[k]] = {{"outside", s.keypoint_visibility[k][0]},
                               {"hidden", s.keypoint_visibility[k][1]},
                               {"visible", s.keypoint_visibility[k][2]}};
    }
    std::vector<double> az_edges, el_edges;
    for (int i = 0; i <= CoverageMap::kAzimuthBins; ++i)
        az_edges.push_back(-180 + i * CoverageMap::kBinDeg);
    for (int i = 0; i <= CoverageMap::kElevationBins; ++i)
        el_edges.push_back(-90 + i * CoverageMap::kBinDeg);
    Json rows = Json::array();
    for (int e = 0; e < CoverageMap::kElevationBins; ++e) {
        Json row = Json::array();
        for (int a = 0; a < CoverageMap::kAzimuthBins; ++a) row.push_back(s.coverage.At(e, a));
        rows.push_back(row);
    }
    const Json j{
        {"images", s.images},
        {"annotations", s.annotations},
        {"fruit", s.fruit},
        {"categories", categories},
        {"fruit_per_image",
         {{"mean", s.images > 0 ? static_cast<double>(s.fruit) / s.images : 0.0},
          {"images_by_count", s.images_by_fruit_count}}},
        {"visib_fract",
         {{"summary", SummaryJson(s.visib_fract)},
          {"histogram", HistogramJson(s.visib_fract_histogram)}}},
        {"distance_m",
         {{"definition", "|cam_t_m2c| / 1000: camera to the centre of the fruit's bounding box"},
          {"summary", SummaryJson(s.distance_m)},
          {"histogram", HistogramJson(s.distance_histogram)}}},
        {"length_mm",
         {{"summary", SummaryJson(s.length_mm)}, {"histogram", HistogramJson(s.length_histogram)}}},
        {"width_mm",
         {{"summary", SummaryJson(s.width_mm)}, {"histogram", HistogramJson(s.width_histogram)}}},
        {"fruit_labels", labels},
        {"assets", {{"distinct", assets.size()}, {"top", top_assets}}},
        {"keypoint_visibility", keypoints},
        {"coverage",
         {{"bin_deg", CoverageMap::kBinDeg},
          {"azimuth_edges_deg", az_edges},
          {"elevation_edges_deg", el_edges},
          {"bins",
           "azimuth bin k is (edge[k], edge[k+1]]; elevation bin k is [edge[k], edge[k+1]), +90 in "
           "the last"},
          {"counts", rows},
          {"counts_layout", "counts[elevation_bin][azimuth_bin]"},
          {"occupied_bins", s.coverage.OccupiedBins()},
          {"total_bins", CoverageMap::kAzimuthBins * CoverageMap::kElevationBins},
          {"occupied_sphere_fraction", s.coverage.OccupiedSphereFraction()}}},
    };
    return j.dump(2) + "\n";
}

std::vector<Plot> RenderStatsPlots(const DatasetStats& s) {
    // The coverage map first: it is the one plot that says what orientations a model will learn.
    std::vector<Plot> plots = {
        {"coverage", "Orientation coverage (azimuth x elevation)", CoveragePlot(s)}};
    std::vector<std::pair<std::string, int64_t>> categories;
    for (const auto& [id, n] : s.annotations_per_category)
        categories.emplace_back(CategoryName(id) + " (" + std::to_string(id) + ")", n);
    plots.push_back(
        {"categories", "Annotations per category",
         CategoryPlot("Annotations per category",
                      Count(s.annotations) + " annotations in " + Count(s.images) + " images",
                      "category (id)", "annotations", categories)});
    plots.push_back({"fruit_per_image", "Fruit per image", FruitPerImagePlot(s)});
    plots.push_back({"visibility", "Fruit visibility",
                     HistogramPlot("Fruit visibility", SummaryLine("", s.visib_fract, 2),
                                   "visib_fract: visible pixels / unoccluded silhouette pixels",
                                   {{"visib_fract", &s.visib_fract_histogram}})});
    plots.push_back(
        {"distance", "Fruit distance",
         HistogramPlot("Fruit distance from the camera", SummaryLine("m", s.distance_m, 3),
                       "|cam_t_m2c| (m): camera to the centre of the fruit's bounding box",
                       {{"distance", &s.distance_histogram}})});
    plots.push_back(
        {"size", "Fruit size",
         HistogramPlot("Fruit size", SizeLine(s),
                       "mm (length along the stem-tip axis, width across it)",
                       {{"length", &s.length_histogram}, {"width", &s.width_histogram}})});
    for (const auto& [key, values] : s.fruit_labels) {
        std::vector<std::pair<std::string, int64_t>> bars(values.begin(), values.end());
        plots.push_back(
            {"label_" + key, "Fruit " + key,
             CategoryPlot("Fruit " + key, "from the annotations' fruit." + key + " labels", key,
                          "fruit", bars)});
    }
    return plots;
}

std::vector<fs::path> WriteStats(const DatasetStats& stats, const fs::path& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
        ThrowBadInput(dir.string() + ": cannot create the output folder" +
                      (ec ? ": " + ec.message() : ""));
    std::vector<fs::path> written;
    exporters::WriteFileAtomically(dir / "stats.json", StatsToJson(stats));
    written.push_back(dir / "stats.json");
    for (const Plot& p : RenderStatsPlots(stats)) {
        exporters::WriteFileAtomically(dir / (p.name + ".png"), exporters::EncodePng(p.image));
        written.push_back(dir / (p.name + ".png"));
    }
    return written;
}

}  // namespace berrysynth::analysis
