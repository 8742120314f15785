#include "exporters/analysis/preview.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "scene/error.h"

namespace berrysynth::analysis {
namespace fs = std::filesystem;
namespace {

constexpr int kMargin = 10;
constexpr int kHeaderHeight = 30;
constexpr int kFooterHeight = 40;
// Sub-pixel drawing: OpenCV takes coordinates in 1/16 px with shift = 4.
constexpr int kShift = 4;
constexpr double kSubpixel = 1 << kShift;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kMutedInk(110, 110, 110);
const cv::Scalar kArrow(0, 235, 255);  // yellow: stands out on red fruit and green leaves
const cv::Scalar kAmodal(200, 200, 200);
const cv::Scalar kPicking(255, 0, 255);  // magenta: a peduncle's picking point, apart from the arrows

void Text(cv::Mat& img, const std::string& s, cv::Point left_middle, double scale,
          const cv::Scalar& color = kInk, int thickness = 1) {
    int baseline = 0;
    const cv::Size size = cv::getTextSize(s, kFont, scale, thickness, &baseline);
    cv::putText(img, s, {left_middle.x, left_middle.y + size.height / 2}, kFont, scale, color,
                thickness, cv::LINE_AA);
}

int TextWidth(const std::string& s, double scale) {
    int baseline = 0;
    return cv::getTextSize(s, kFont, scale, 1, &baseline).width;
}

std::string Fixed(double v, int decimals) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

// 1.20 -> "1.2", 2.00 -> "2": round tick values need no trailing zeros.
std::string Short(double v) {
    std::string s = Fixed(v, 2);
    s.erase(s.find_last_not_of('0') + 1);
    if (s.back() == '.') s.pop_back();
    return s;
}

// A bright colour per instance id, the same in the outline and in the false-colour panel;
// golden-ratio hue steps keep neighbouring ids apart.
cv::Scalar InstanceColor(int id) {
    const double hue = std::fmod(id * 0.6180339887498949, 1.0) * 6;
    const double saturation = id % 2 ? 0.85 : 0.6, value = id % 3 ? 1.0 : 0.8;
    const int sector = static_cast<int>(hue);
    const double f = hue - sector;
    const double p = value * (1 - saturation), q = value * (1 - saturation * f),
                 t = value * (1 - saturation * (1 - f));
    double r = 0, g = 0, b = 0;
    switch (sector % 6) {
        case 0:
            r = value, g = t, b = p;
            break;
        case 1:
            r = q, g = value, b = p;
            break;
        case 2:
            r = p, g = value, b = t;
            break;
        case 3:
            r = p, g = q, b = value;
            break;
        case 4:
            r = t, g = p, b = value;
            break;
        default:
            r = value, g = p, b = q;
            break;
    }
    return cv::Scalar(255 * b, 255 * g, 255 * r);
}

// Pixel (u, v) of the full image to the panel's sub-pixel grid (pixel centres map to centres).
cv::Point ToPanel(double u, double v, double scale) {
    return {static_cast<int>(std::lround(((u + 0.5) * scale - 0.5) * kSubpixel)),
            static_cast<int>(std::lround(((v + 0.5) * scale - 0.5) * kSubpixel))};
}

// The outer edges of the pixels x .. x + w - 1 and y .. y + h - 1.
void Box(cv::Mat& panel, const std::array<int, 4>& box, double scale, const cv::Scalar& color,
         int thickness) {
    if (box[2] <= 0 || box[3] <= 0) return;
    const cv::Point a(static_cast<int>(std::lround((box[0] * scale) * kSubpixel)),
                      static_cast<int>(std::lround((box[1] * scale) * kSubpixel)));
    const cv::Point b(static_cast<int>(std::lround(((box[0] + box[2]) * scale - 1) * kSubpixel)),
                      static_cast<int>(std::lround(((box[1] + box[3]) * scale - 1) * kSubpixel)));
    cv::rectangle(panel, a, b, color, thickness, cv::LINE_AA, kShift);
}

cv::Mat Load(const fs::path& dir, const std::string& name, int type, const exporters::ImageRecord& im,
             const cv::Size& size) {
    const fs::path path = dir / name;
    if (!fs::is_regular_file(path))
        ThrowBadInput(path.string() + ": file is missing (image id " + std::to_string(im.id) + ")");
    cv::Mat m =
        cv::imread(path.string(), type == CV_8UC3 ? cv::IMREAD_COLOR : cv::IMREAD_UNCHANGED);
    if (m.empty()) ThrowBadInput(path.string() + ": cannot be decoded as an image");
    if (m.type() != type) {
        ThrowBadInput(path.string() + ": expected pixel type " + cv::typeToString(type) +
                      ", found " + cv::typeToString(m.type()) + "; run berrysynth validate");
    }
    if (m.size() != size) {
        ThrowBadInput(path.string() + ": expected " + std::to_string(size.width) + "x" +
                      std::to_string(size.height) + ", found " + std::to_string(m.cols) + "x" +
                      std::to_string(m.rows));
    }
    return m;
}

// The part of turbo that stays clear of black (no depth) at both ends: blue (far) to red (near).
constexpr int kTurboFar = 28, kTurboNear = 232;

cv::Mat Turbo() {
    cv::Mat index(1, 256, CV_8UC1);
    for (int i = 0; i < 256; ++i) index.at<uint8_t>(0, i) = static_cast<uint8_t>(i);
    cv::Mat palette;
    cv::applyColorMap(index, palette, cv::COLORMAP_TURBO);
    return palette;
}

// Colours follow inverse depth, as in disparity maps: the fruit close to the camera get most of
// the colour range, and a far ground plane does not flatten them to one colour.
struct DepthScale {
    double near_m = 0, far_m = 0;
    double T(double depth_m) const {  // 1 at near, 0 at far
        return far_m > near_m ? (1 / depth_m - 1 / far_m) / (1 / near_m - 1 / far_m) : 1;
    }
    int PaletteIndex(double depth_m) const {
        return static_cast<int>(
            std::lround(kTurboFar + std::clamp(T(depth_m), 0.0, 1.0) * (kTurboNear - kTurboFar)));
    }
};

struct DepthPanel {
    cv::Mat image;  // full resolution, BGR
    DepthScale scale;
    bool any = false;
};

DepthPanel ColorDepth(const cv::Mat& depth_units, double unit_m) {
    DepthPanel d;
    double lo = 0, hi = 0;
    const cv::Mat valid = depth_units > 0;
    d.any = cv::countNonZero(valid) > 0;
    d.image = cv::Mat(depth_units.size(), CV_8UC3, cv::Scalar(0, 0, 0));
    if (!d.any) return d;
    cv::minMaxLoc(depth_units, &lo, &hi, nullptr, nullptr, valid);
    d.scale = {lo * unit_m, hi * unit_m};
    // One palette index per depth unit value: a lookup table over the 16-bit range in use.
    const cv::Mat palette = Turbo();
    std::vector<cv::Vec3b> lut(static_cast<size_t>(hi) + 1);
    for (int v = static_cast<int>(lo); v <= static_cast<int>(hi); ++v)
        lut[v] = palette.at<cv::Vec3b>(0, d.scale.PaletteIndex(v * unit_m));
    for (int y = 0; y < depth_units.rows; ++y) {
        const uint16_t* src = depth_units.ptr<uint16_t>(y);
        cv::Vec3b* dst = d.image.ptr<cv::Vec3b>(y);
        for (int x = 0; x < depth_units.cols; ++x) {
            if (src[x] != 0) dst[x] = lut[src[x]];
        }
    }
    return d;
}

// A horizontal colour bar for the depth panel, near on the left, with depth ticks placed by
// the same inverse-depth scale; labels that would collide are left out.
void DepthBar(cv::Mat& row, const DepthScale& scale, cv::Rect bar) {
    const cv::Mat palette = Turbo();
    for (int i = 0; i < bar.width; ++i) {
        const double t = 1 - static_cast<double>(i) / std::max(1, bar.width - 1);
        const int index = static_cast<int>(std::lround(kTurboFar + t * (kTurboNear - kTurboFar)));
        const cv::Vec3b c = palette.at<cv::Vec3b>(0, index);
        cv::line(row, {bar.x + i, bar.y}, {bar.x + i, bar.br().y - 1}, cv::Scalar(c[0], c[1], c[2]),
                 1);
    }
    auto x_of = [&](double depth_m) {
        return bar.x + static_cast<int>(std::lround((1 - scale.T(depth_m)) * (bar.width - 1)));
    };
    // Round depths, dense enough that inverse-depth spacing still leaves some near each end.
    std::vector<double> ticks = {scale.near_m};
    if (scale.far_m > scale.near_m) {
        for (double decade = std::pow(10.0, std::floor(std::log10(scale.near_m)));
             decade < scale.far_m; decade *= 10) {
            for (double m : {1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0}) {
                const double v = m * decade;
                if (v > scale.near_m * 1.0001 && v < scale.far_m * 0.9999) ticks.push_back(v);
            }
        }
        ticks.push_back(scale.far_m);
    }
    int last_right = -1000;
    for (size_t i = 0; i < ticks.size(); ++i) {
        const bool end = i == 0 || i + 1 == ticks.size();
        const std::string label = end ? Fixed(ticks[i], 3) : Short(ticks[i]);
        const int x = x_of(ticks[i]);
        const int w = TextWidth(label, 0.4);
        int left = std::clamp(x - w / 2, bar.x, bar.br().x - w);
        // The far end label always shows; an inner one gives way to it.
        if (!end && (left < last_right + 6 ||
                     left + w + 6 > bar.br().x - TextWidth(Fixed(scale.far_m, 3), 0.4)))
            continue;
        if (i + 1 == ticks.size() && left < last_right + 6) continue;
        cv::line(row, {x, bar.br().y}, {x, bar.br().y + 3}, kInk, 1);
        Text(row, label, {left, bar.br().y + 11}, 0.4, kMutedInk);
        last_right = left + w;
    }
}

cv::Mat ColorInstances(const cv::Mat& ids) {
    cv::Mat out(ids.size(), CV_8UC3, cv::Scalar(0, 0, 0));
    std::map<uint16_t, cv::Vec3b> cache;
    for (int y = 0; y < ids.rows; ++y) {
        const uint16_t* row = ids.ptr<uint16_t>(y);
        cv::Vec3b* dst = out.ptr<cv::Vec3b>(y);
        for (int x = 0; x < ids.cols; ++x) {
            if (row[x] == 0) continue;
            auto it = cache.find(row[x]);
            if (it == cache.end()) {
                const cv::Scalar c = InstanceColor(row[x]);
                it = cache
                         .emplace(row[x],
                                  cv::Vec3b(static_cast<uint8_t>(c[0]), static_cast<uint8_t>(c[1]),
                                            static_cast<uint8_t>(c[2])))
                         .first;
            }
            dst[x] = it->second;
        }
    }
    return out;
}

cv::Mat Resize(const cv::Mat& full, cv::Size size, int interpolation) {
    cv::Mat out;
    cv::resize(full, out, size, 0, 0, interpolation);
    return out;
}

void DrawLabels(cv::Mat& panel, const exporters::FrameRecord& frame, double scale) {
    const scene::CameraIntrinsics& camera = frame.image.camera;
    // Outlines and boxes first, then all arrows, so that no outline covers an arrow.
    for (const exporters::AnnotationRecord& a : frame.annotations) {
        const cv::Scalar color = InstanceColor(a.instance_id);
        if (a.bbox_amodal != a.bbox) Box(panel, a.bbox_amodal, scale, kAmodal, 1);
        Box(panel, a.bbox, scale, color, 1);
        const cv::Mat mask = Decode(a.segmentation);
        if (mask.empty()) continue;
        std::vector<std::vector<cv::Point>> contours;
        cv::findContours(mask, contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
        for (auto& contour : contours) {
            for (cv::Point& p : contour) p = ToPanel(p.x, p.y, scale);
        }
        cv::polylines(panel, contours, true, color, 1, cv::LINE_AA, kShift);
    }
    // A peduncle's picking point: a cross, filled ring when visible (flag 2), open when hidden.
    for (const exporters::AnnotationRecord& a : frame.annotations) {
        if (!a.peduncle || a.keypoints.size() != 3 || a.keypoints[1].visibility == 0) continue;
        const exporters::Keypoint& k = a.keypoints[1];
        const cv::Point at = ToPanel(k.u, k.v, scale);
        const int r = static_cast<int>(3 * kSubpixel);
        for (const cv::Point d : {cv::Point(r, r), cv::Point(r, -r)}) {
            cv::line(panel, at - d, at + d, cv::Scalar(0, 0, 0), 3, cv::LINE_AA, kShift);
            cv::line(panel, at - d, at + d, kPicking, 1, cv::LINE_AA, kShift);
        }
        cv::circle(panel, at, r, kPicking, k.visibility == 2 ? cv::FILLED : 1, cv::LINE_AA, kShift);
    }
    for (const exporters::AnnotationRecord& a : frame.annotations) {
        if (!a.fruit) continue;
        const auto& s = a.fruit->stem_cam;
        const auto& t = a.fruit->tip_cam;
        const auto stem = camera.Project(Eigen::Vector3d(s[0], s[1], s[2]));
        const auto tip = camera.Project(Eigen::Vector3d(t[0], t[1], t[2]));
        if (!stem || !tip) continue;
        const cv::Point from = ToPanel(stem->x(), stem->y(), scale),
                        to = ToPanel(tip->x(), tip->y(), scale);
        const double length_px = std::hypot(to.x - from.x, to.y - from.y) / kSubpixel;
        // A fruit seen end-on has a short arrow: keep its head a readable size, not a fraction.
        const double head = length_px > 0 ? std::clamp(7.0 / length_px, 0.2, 0.6) : 0.2;
        cv::arrowedLine(panel, from, to, cv::Scalar(0, 0, 0), 4, cv::LINE_AA, kShift, head);
        cv::arrowedLine(panel, from, to, kArrow, 2, cv::LINE_AA, kShift, head);
        const exporters::Keypoint& k = a.keypoints[0];
        if (k.visibility > 0) {
            const cv::Point at = ToPanel(k.u, k.v, scale);
            const int r = static_cast<int>(3.5 * kSubpixel);
            cv::circle(panel, at, r, cv::Scalar(0, 0, 0), k.visibility == 2 ? cv::FILLED : 3,
                       cv::LINE_AA, kShift);
            cv::circle(panel, at, r, kArrow, k.visibility == 2 ? cv::FILLED : 1, cv::LINE_AA,
                       kShift);
        }
    }
}

void Paste(cv::Mat& canvas, const cv::Mat& panel, cv::Point at) {
    panel.copyTo(canvas(cv::Rect(at, panel.size())));
    cv::rectangle(canvas, cv::Rect(at.x - 1, at.y - 1, panel.cols + 2, panel.rows + 2),
                  cv::Scalar(160, 160, 160), 1);
}

}  // namespace

std::vector<int64_t> SpreadFrames(const exporters::Dataset& dataset, int count) {
    BERRYSYNTH_CHECK(count >= 0);
    std::vector<int64_t> out;
    const size_t n = dataset.frames.size();
    if (n == 0 || count == 0) return out;
    const size_t k = std::min<size_t>(count, n);
    for (size_t i = 0; i < k; ++i) {
        const size_t at = k == 1 ? 0 : (i * (n - 1) + (k - 1) / 2) / (k - 1);
        out.push_back(dataset.frames[at].image.frame_index);
    }
    return out;
}

cv::Mat RenderPreviewRow(const fs::path& dir, const exporters::FrameRecord& frame, int panel_width) {
    BERRYSYNTH_CHECK(panel_width >= 64);
    const exporters::ImageRecord& im = frame.image;
    const cv::Size size(im.width, im.height);
    const cv::Mat rgb = Load(dir, im.file_name, CV_8UC3, im, size);
    // A raw depth stream (depth_alignment: depth) has its own size; its panel is stretched to
    // the colour panel's.
    const cv::Mat depth = Load(dir, im.depth_file_name, CV_16UC1, im,
                               im.depth_camera ? cv::Size(im.depth_camera->width, im.depth_camera->height) : size);
    const cv::Mat ids = Load(dir, im.instances_file_name, CV_16UC1, im, size);
    const double scale = static_cast<double>(panel_width) / im.width;
    const cv::Size panel_size(panel_width,
                              std::max(1, static_cast<int>(std::lround(im.height * scale))));

    cv::Mat labelled = Resize(rgb, panel_size, cv::INTER_AREA);
    DrawLabels(labelled, frame, scale);
    const DepthPanel depth_panel = ColorDepth(depth, im.depth_unit_m);
    // Nearest neighbour keeps the false colours and the no-depth black exact.
    const cv::Mat depth_small = Resize(depth_panel.image, panel_size, cv::INTER_NEAREST);
    const cv::Mat ids_small = Resize(ColorInstances(ids), panel_size, cv::INTER_NEAREST);

    const int width = 3 * panel_width + 4 * kMargin;
    cv::Mat row(kHeaderHeight + panel_size.height + kFooterHeight, width, CV_8UC3, kWhite);
    int fruit = 0, peduncles = 0;
    for (const exporters::AnnotationRecord& a : frame.annotations) {
        fruit += a.fruit.has_value();
        peduncles += a.peduncle.has_value();
    }
    const int others = static_cast<int>(frame.annotations.size()) - fruit - peduncles;
    std::string caption = "frame " + std::to_string(im.frame_index) + "   (image id " +
                          std::to_string(im.id) + ", " + im.file_name + ")   " +
                          std::to_string(fruit) + " fruit";
    if (peduncles > 0) caption += ", " + std::to_string(peduncles) + " peduncles";
    if (others > 0) caption += ", " + std::to_string(others) + " other annotations";
    Text(row, caption, {kMargin, kHeaderHeight / 2}, 0.55, kInk, 1);

    const int y = kHeaderHeight;
    Paste(row, labelled, {kMargin, y});
    Paste(row, depth_small, {2 * kMargin + panel_width, y});
    Paste(row, ids_small, {3 * kMargin + 2 * panel_width, y});

    const int caption_y = y + panel_size.height + 14;
    Text(row, "RGB + masks, boxes, stem-to-tip arrows", {kMargin, caption_y}, 0.45, kMutedInk);
    const int bar_x = 2 * kMargin + panel_width;
    if (depth_panel.any) {
        const std::string title = "depth (m), colour ~ 1/z";
        Text(row, title, {bar_x, caption_y}, 0.45, kMutedInk);
        const int bar_left = bar_x + TextWidth(title, 0.45) + 10;
        DepthBar(row, depth_panel.scale,
                 cv::Rect(bar_left, caption_y - 6, bar_x + panel_width - bar_left, 10));
        Text(row, "black: no depth", {bar_x, caption_y + 18}, 0.4, kMutedInk);
    } else {
        Text(row, "depth: no valid pixel", {bar_x, caption_y}, 0.45, kMutedInk);
    }
    std::vector<bool> seen(65536, false);
    int distinct_ids = 0;
    for (int r = 0; r < ids.rows; ++r) {
        const uint16_t* p = ids.ptr<uint16_t>(r);
        for (int c = 0; c < ids.cols; ++c) {
            if (p[c] != 0 && !seen[p[c]]) seen[p[c]] = true, ++distinct_ids;
        }
    }
    Text(row,
         "instances: " + std::to_string(distinct_ids) + " ids in the map, " +
             std::to_string(frame.annotations.size()) + " annotated",
         {3 * kMargin + 2 * panel_width, caption_y}, 0.45, kMutedInk);
    return row;
}

cv::Mat RenderPreviewLegend(int width) {
    cv::Mat legend(34, width, CV_8UC3, kWhite);
    int x = kMargin;
    const int y = 17;
    auto item = [&](const std::string& text) {
        Text(legend, text, {x, y}, 0.45, kInk);
        x += TextWidth(text, 0.45) + 24;
    };
    cv::arrowedLine(legend, {x, y}, {x + 30, y}, cv::Scalar(0, 0, 0), 4, cv::LINE_AA, 0, 0.3);
    cv::arrowedLine(legend, {x, y}, {x + 30, y}, kArrow, 2, cv::LINE_AA, 0, 0.3);
    x += 38;
    item("stem -> tip (stem_cam, tip_cam projected)");
    cv::circle(legend, {x + 4, y}, 4, kArrow, cv::FILLED, cv::LINE_AA);
    cv::circle(legend, {x + 18, y}, 4, kArrow, 1, cv::LINE_AA);
    x += 28;
    item("stem keypoint visible / hidden");
    cv::circle(legend, {x + 4, y}, 3, kPicking, cv::FILLED, cv::LINE_AA);
    cv::circle(legend, {x + 18, y}, 3, kPicking, 1, cv::LINE_AA);
    for (const int cx : {x + 4, x + 18}) {
        cv::line(legend, {cx - 3, y - 3}, {cx + 3, y + 3}, kPicking, 1, cv::LINE_AA);
        cv::line(legend, {cx - 3, y + 3}, {cx + 3, y - 3}, kPicking, 1, cv::LINE_AA);
    }
    x += 28;
    item("picking point visible / hidden");
    cv::rectangle(legend, cv::Rect(x, y - 7, 20, 14), InstanceColor(3), 1);
    x += 26;
    item("mask outline + box (colour of the instance)");
    cv::rectangle(legend, cv::Rect(x, y - 7, 20, 14), kAmodal, 1);
    x += 26;
    item("amodal box");
    cv::line(legend, {0, legend.rows - 1}, {width - 1, legend.rows - 1}, cv::Scalar(200, 200, 200),
             1);
    return legend;
}

cv::Mat RenderContactSheet(const fs::path& dir, const exporters::Dataset& dataset,
                           const std::vector<int64_t>& frame_indices, int panel_width) {
    std::map<int64_t, const exporters::FrameRecord*> by_index;
    for (const exporters::FrameRecord& f : dataset.frames) by_index[f.image.frame_index] = &f;
    std::vector<cv::Mat> rows;
    const int width = 3 * panel_width + 4 * kMargin;
    rows.push_back(RenderPreviewLegend(width));
    for (int64_t index : frame_indices) {
        auto it = by_index.find(index);
        if (it == by_index.end() && dataset.unfinished) {
            ThrowBadInput(dir.string() + ": no finished frame with index " + std::to_string(index) +
                          " (the run is unfinished: " + std::to_string(dataset.unfinished->finished) +
                          " of " + std::to_string(dataset.unfinished->frame_count) + " frames finished)");
        }
        if (it == by_index.end()) {
            const std::string range = dataset.frames.empty()
                                          ? "the dataset has no frames"
                                          : "frames run from " +
                                                std::to_string(by_index.begin()->first) + " to " +
                                                std::to_string(by_index.rbegin()->first);
            ThrowBadInput((dir / "annotations.json").string() + ": no frame with index " +
                          std::to_string(index) + " (" + range + ")");
        }
        rows.push_back(RenderPreviewRow(dir, *it->second, panel_width));
    }
    // Rows of images with different sizes are padded to the widest one.
    int widest = 0;
    for (const cv::Mat& r : rows) widest = std::max(widest, r.cols);
    for (cv::Mat& r : rows) {
        if (r.cols < widest)
            cv::copyMakeBorder(r, r, 0, 0, 0, widest - r.cols, cv::BORDER_CONSTANT, kWhite);
    }
    cv::Mat sheet;
    cv::vconcat(rows, sheet);
    return sheet;
}

}  // namespace berrysynth::analysis
