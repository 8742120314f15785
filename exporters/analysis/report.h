// `berrysynth report`: one HTML page that tells what a dataset holds and shows it: the numbers of
// `berrysynth stats` as tables, its plots, and a gallery of preview rows. The page is one file
// that opens offline and can be mailed or attached to a paper's supplement: images are embedded
// as base64 PNG data URIs, the CSS is inline, it loads nothing and runs no script.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "exporters/analysis/stats.h"
#include "exporters/dataset.h"

namespace berrysynth::analysis {

struct ReportOptions {
    int gallery_frames = 6;  // preview rows, spread evenly over the dataset
    int panel_width = 400;   // pixels per preview panel; three panels per row
};

// The page for the dataset in `dataset_dir` (already read into `dataset`).
std::string RenderReportHtml(const std::filesystem::path& dataset_dir, const exporters::Dataset& dataset,
                             const DatasetStats& stats, const ReportOptions& options);

// Reads the dataset, renders the page and writes it to `output` (its folder is created);
// returns how far the run got where it is unfinished (the page says so too).
std::optional<exporters::RunProgress> WriteReport(const std::filesystem::path& dataset_dir,
                                                  const std::filesystem::path& output,
                                                  const ReportOptions& options);

// Standard base64 (RFC 4648, with padding), for data URIs.
std::string Base64(const std::string& bytes);
// Text made safe for HTML element content and attribute values.
std::string HtmlEscape(const std::string& text);

}  // namespace berrysynth::analysis
