#include "exporters/analysis/report.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

#include "exporters/analysis/preview.h"
#include "exporters/coco_json.h"
#include "exporters/dataset_writer.h"
#include "exporters/png_encoder.h"
#include "scene/error.h"
#include "scene/frame.h"

namespace berrysynth::analysis {
namespace fs = std::filesystem;
namespace {

// Inline and small: the page must read well printed and on a laptop, with no external font.
constexpr const char* kStyle = R"css(
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif;
       margin: 24px auto; max-width: 1340px; padding: 0 16px; color: #222; background: #fff;
       line-height: 1.4; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
h2 { font-size: 1.25em; margin-top: 1.8em; border-bottom: 1px solid #ccc; padding-bottom: 0.2em; }
h3 { font-size: 1.05em; margin: 1.2em 0 0.4em; }
p.meta { color: #555; margin-top: 0; }
table { border-collapse: collapse; margin: 0.4em 0 1em; font-size: 0.92em; }
th, td { border: 1px solid #ccc; padding: 3px 10px; text-align: left; }
td.n, th.n { text-align: right; font-variant-numeric: tabular-nums; }
th { background: #f2f2f2; }
.tables { display: flex; flex-wrap: wrap; gap: 0 32px; align-items: flex-start; }
figure { margin: 1em 0 1.6em; }
figure img { max-width: 100%; height: auto; border: 1px solid #ddd; }
figcaption { color: #555; font-size: 0.9em; margin-top: 0.3em; }
code { background: #f4f4f4; padding: 0 3px; }
footer { margin-top: 3em; color: #777; font-size: 0.85em; }
)css";

std::string Num(double v, int decimals) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

std::string Int(int64_t v) { return std::to_string(v); }

std::string Cell(const std::string& text, bool numeric = false) {
    return std::string(numeric ? "<td class=\"n\">" : "<td>") + HtmlEscape(text) + "</td>";
}

std::string Header(const std::vector<std::string>& names, size_t text_columns = 1) {
    std::string out = "<tr>";
    for (size_t i = 0; i < names.size(); ++i) {
        out += std::string(i < text_columns ? "<th>" : "<th class=\"n\">") + HtmlEscape(names[i]) +
               "</th>";
    }
    return out + "</tr>\n";
}

std::string Image(const cv::Mat& image, const std::string& alt) {
    const std::string png = exporters::EncodePng(image);
    return "<img src=\"data:image/png;base64," + Base64(png) +
           "\" width=\"" + Int(image.cols) + "\" height=\"" + Int(image.rows) + "\" alt=\"" +
           HtmlEscape(alt) + "\">";
}

std::string SummaryRow(const std::string& name, const std::vector<double>& values, int decimals) {
    const Summary s = Summary::Of(values);
    std::string row = "<tr>" + Cell(name) + Cell(Int(s.n), true);
    for (double v : {s.min, s.p05, s.median, s.mean, s.p95, s.max})
        row += Cell(s.n ? Num(v, decimals) : "-", true);
    return row + "</tr>\n";
}

std::string Tables(const exporters::Dataset& dataset, const DatasetStats& s) {
    std::ostringstream h;
    h << "<div class=\"tables\">\n<div><h3>Totals</h3><table>\n";
    h << "<tr>" << Cell("images") << Cell(Int(s.images), true) << "</tr>\n";
    h << "<tr>" << Cell("annotations") << Cell(Int(s.annotations), true) << "</tr>\n";
    h << "<tr>" << Cell("fruit (with orientation labels)") << Cell(Int(s.fruit), true) << "</tr>\n";
    h << "<tr>" << Cell("fruit per image, mean")
      << Cell(s.images ? Num(static_cast<double>(s.fruit) / s.images, 2) : "-", true) << "</tr>\n";
    h << "<tr>" << Cell("images without fruit")
      << Cell(Int(s.images_by_fruit_count.empty() ? 0 : s.images_by_fruit_count[0]), true)
      << "</tr>\n";
    h << "<tr>" << Cell("distinct fruit assets")
      << Cell(Int(static_cast<int64_t>(s.assets.size())), true) << "</tr>\n";
    h << "<tr>" << Cell("orientation bins occupied (10 x 10 deg)")
      << Cell(Int(s.coverage.OccupiedBins()) + " / " +
                  Int(CoverageMap::kAzimuthBins * CoverageMap::kElevationBins),
              true)
      << "</tr>\n";
    h << "<tr>" << Cell("sphere of directions covered")
      << Cell(Num(100 * s.coverage.OccupiedSphereFraction(), 1) + " %", true) << "</tr>\n";
    h << "</table></div>\n";

    h << "<div><h3>Annotations per category</h3><table>\n"
      << Header({"id", "name", "annotations"}, 2);
    for (const auto& [id, n] : s.annotations_per_category)
        h << "<tr>" << Cell(Int(id)) << Cell(CategoryName(id)) << Cell(Int(n), true) << "</tr>\n";
    h << "</table>\n";
    h << "<h3>Keypoint visibility (fruit)</h3><table>\n"
      << Header({"keypoint", "visible (2)", "hidden (1)", "outside (0)"});
    const auto names = scene::KeypointNames(scene::Category::kFruit);
    for (int k = 0; k < 2; ++k) {
        h << "<tr>" << Cell(names[k]) << Cell(Int(s.keypoint_visibility[k][2]), true)
          << Cell(Int(s.keypoint_visibility[k][1]), true)
          << Cell(Int(s.keypoint_visibility[k][0]), true) << "</tr>\n";
    }
    h << "</table></div>\n";

    for (const auto& [key, values] : s.fruit_labels) {
        h << "<div><h3>Fruit " << HtmlEscape(key) << "</h3><table>\n"
          << Header({key, "fruit", "share"});
        int64_t total = 0;
        for (const auto& [value, n] : values) total += n;
        for (const auto& [value, n] : values) {
            h << "<tr>" << Cell(value) << Cell(Int(n), true)
              << Cell(Num(100.0 * n / std::max<int64_t>(total, 1), 1) + " %", true) << "</tr>\n";
        }
        h << "</table></div>\n";
    }
    h << "</div>\n";

    h << "<h3>Fruit quantities</h3><table>\n"
      << Header({"quantity", "n", "min", "p05", "median", "mean", "p95", "max"});
    h << SummaryRow("visib_fract", s.visib_fract, 3);
    h << SummaryRow("distance |cam_t_m2c| (m)", s.distance_m, 3);
    h << SummaryRow("length (mm)", s.length_mm, 1);
    h << SummaryRow("width (mm)", s.width_mm, 1);
    h << "</table>\n";

    if (!dataset.frames.empty()) {
        const scene::CameraIntrinsics& k = dataset.frames.front().image.camera;
        h << "<h3>Camera (first image)</h3><table>\n"
          << Header({"name", "size", "fx", "fy", "cx", "cy", "distortion"}, 2);
        h << "<tr>" << Cell(k.name) << Cell(Int(k.width) + " x " + Int(k.height))
          << Cell(Num(k.fx, 2), true) << Cell(Num(k.fy, 2), true) << Cell(Num(k.cx, 2), true)
          << Cell(Num(k.cy, 2), true) << Cell(scene::DistortionModelName(k.distortion), true)
          << "</tr>\n";
        h << "</table>\n";
    }
    return h.str();
}

}  // namespace

std::string Base64(const std::string& bytes) {
    static constexpr char kAlphabet[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const uint32_t v = (static_cast<uint8_t>(bytes[i]) << 16) |
                           (static_cast<uint8_t>(bytes[i + 1]) << 8) |
                           static_cast<uint8_t>(bytes[i + 2]);
        out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63], kAlphabet[(v >> 6) & 63],
                kAlphabet[v & 63]};
    }
    if (i + 1 == bytes.size()) {
        const uint32_t v = static_cast<uint8_t>(bytes[i]) << 16;
        out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63], '=', '='};
    } else if (i + 2 == bytes.size()) {
        const uint32_t v =
            (static_cast<uint8_t>(bytes[i]) << 16) | (static_cast<uint8_t>(bytes[i + 1]) << 8);
        out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63], kAlphabet[(v >> 6) & 63], '='};
    }
    return out;
}

std::string HtmlEscape(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&#39;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

std::string RenderReportHtml(const fs::path& dir, const exporters::Dataset& dataset, const DatasetStats& stats,
                             const ReportOptions& options) {
    BERRYSYNTH_CHECK(options.gallery_frames >= 0);
    std::ostringstream h;
    const std::string name = fs::absolute(dir).lexically_normal().string();
    h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      << "<title>berrysynth report: " << HtmlEscape(name) << "</title>\n<style>" << kStyle
      << "</style>\n</head>\n<body>\n";
    h << "<h1>berrysynth dataset report</h1>\n<p class=\"meta\"><code>" << HtmlEscape(name)
      << "</code><br>\n"
      << HtmlEscape(dataset.info.description) << "; generated by "
      << HtmlEscape(dataset.info.generator) << " on " << HtmlEscape(dataset.info.date_created)
      << "; seed " << dataset.info.seed << "; format version " << dataset.info.format_version
      << "; scene spec sha256 <code>" << HtmlEscape(dataset.info.scene_spec_sha256)
      << "</code></p>\n";
    if (dataset.unfinished) {
        h << "<p><strong>Unfinished run:</strong> " << dataset.unfinished->finished << " of "
          << dataset.unfinished->frame_count
          << " frames finished, and this page shows those only; <code>annotations.json</code> "
             "is written when <code>berrysynth render --resume</code> completes the run.</p>\n";
    }

    h << "<h2>Statistics</h2>\n" << Tables(dataset, stats);

    h << "<h2>Plots</h2>\n";
    for (const Plot& p : RenderStatsPlots(stats)) {
        h << "<figure id=\"plot-" << HtmlEscape(p.name) << "\">" << Image(p.image, p.title)
          << "<figcaption>" << HtmlEscape(p.title) << "; " << HtmlEscape(p.name)
          << ".png of <code>berrysynth stats</code></figcaption></figure>\n";
    }

    const std::vector<int64_t> frames = SpreadFrames(dataset, options.gallery_frames);
    h << "<h2>Preview gallery</h2>\n<p class=\"meta\">" << frames.size() << " of "
      << dataset.frames.size()
      << " frames, spread evenly over the dataset. Left: the RGB with each annotation's mask "
         "outline and box and each fruit's "
         "stem-to-tip arrow (<code>stem_cam</code> to <code>tip_cam</code>, projected with the "
         "image's camera). Middle: the depth "
         "file. Right: the instance map.</p>\n";
    if (!frames.empty()) {
        h << "<figure>" << Image(RenderPreviewLegend(3 * options.panel_width + 40), "legend")
          << "</figure>\n";
    }
    std::map<int64_t, const exporters::FrameRecord*> by_index;
    for (const exporters::FrameRecord& f : dataset.frames) by_index[f.image.frame_index] = &f;
    for (int64_t index : frames) {
        const exporters::FrameRecord& frame = *by_index.at(index);
        h << "<figure id=\"frame-" << index << "\">"
          << Image(RenderPreviewRow(dir, frame, options.panel_width), "frame " + Int(index))
          << "</figure>\n";
    }
    h << "<footer>Written by <code>berrysynth report</code>; the same numbers are in "
         "<code>stats.json</code> of "
         "<code>berrysynth stats</code>. This page is self-contained: it loads no file and runs no "
         "script.</footer>\n";
    h << "</body>\n</html>\n";
    return h.str();
}

std::optional<exporters::RunProgress> WriteReport(const fs::path& dir, const fs::path& output,
                                                  const ReportOptions& options) {
    const exporters::Dataset dataset = exporters::ReadDataset(dir);
    const DatasetStats stats = ComputeStats(dataset);
    const std::string html = RenderReportHtml(dir, dataset, stats, options);
    if (output.has_parent_path()) {
        std::error_code ec;
        fs::create_directories(output.parent_path(), ec);
        if (ec)
            ThrowBadInput(output.parent_path().string() +
                          ": cannot create the folder for the report: " + ec.message());
    }
    exporters::WriteFileAtomically(output, html);
    return dataset.unfinished;
}

}  // namespace berrysynth::analysis
