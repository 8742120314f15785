// COCO run-length encoding of binary masks, bit-exact with pycocotools (maskApi.c).
// Masks are scanned column by column; counts alternate zeros and ones, starting with zeros.
#pragma once

#include <opencv2/core.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace berrysynth::exporters {

struct Rle {
    int height = 0;
    int width = 0;
    std::vector<uint32_t> counts;

    int64_t Area() const;  // pixels set: the sum of the odd-index runs
    // Tight box [x, y, w, h] of the set pixels (w = xmax - xmin + 1); nullopt when empty.
    std::optional<cv::Rect> Bbox() const;
    bool operator==(const Rle&) const = default;
};

// Encodes, in one pass over `labels` (CV_16U), the mask of every non-zero value that occurs.
std::unordered_map<uint16_t, Rle> EncodeLabels(const cv::Mat& labels);
// Encodes the pixels of `labels` equal to `value` (EncodeLabels' mask of it, or an empty one).
Rle EncodeLabel(const cv::Mat& labels, uint16_t value);
// Encodes a CV_8U mask (non-zero = set).
Rle EncodeMask(const cv::Mat& mask);
// A CV_8U mask with 1 where set.
cv::Mat Decode(const Rle& rle);

// pycocotools' compressed string form (rleToString / rleFrString).
std::string ToCompressedString(const std::vector<uint32_t>& counts);
// nullopt when the string is malformed or its counts do not sum to height * width.
std::optional<Rle> FromCompressedString(const std::string& s, int height, int width);

}  // namespace berrysynth::exporters
