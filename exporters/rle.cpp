#include "exporters/rle.h"

#include "scene/error.h"

namespace berrysynth::exporters {
namespace {

// Column-major runs of pixels for which is_set(y, x) holds.
template <typename IsSet>
Rle EncodeWith(int height, int width, const IsSet& is_set) {
    Rle rle{height, width, {}};
    bool current = false;
    uint32_t run = 0;
    for (int x = 0; x < width; ++x) {
        for (int y = 0; y < height; ++y) {
            const bool v = is_set(y, x);
            if (v != current) {
                rle.counts.push_back(run);
                run = 0;
                current = v;
            }
            ++run;
        }
    }
    rle.counts.push_back(run);
    return rle;
}

}  // namespace

int64_t Rle::Area() const {
    int64_t area = 0;
    for (size_t i = 1; i < counts.size(); i += 2) area += counts[i];
    return area;
}

std::optional<cv::Rect> Rle::Bbox() const {
    if (Area() == 0) return std::nullopt;
    int x_min = width, x_max = -1, y_min = height, y_max = -1;
    int64_t k = 0;
    for (size_t i = 0; i < counts.size(); ++i) {
        if (i % 2 == 1 && counts[i] > 0) {
            const int64_t first = k, last = k + counts[i] - 1;
            const int x0 = static_cast<int>(first / height), x1 = static_cast<int>(last / height);
            x_min = std::min(x_min, x0);
            x_max = std::max(x_max, x1);
            if (x0 == x1) {
                y_min = std::min(y_min, static_cast<int>(first % height));
                y_max = std::max(y_max, static_cast<int>(last % height));
            } else {  // the run wraps over a column: it covers the top and the bottom row
                y_min = 0;
                y_max = height - 1;
            }
        }
        k += counts[i];
    }
    return cv::Rect(x_min, y_min, x_max - x_min + 1, y_max - y_min + 1);
}

std::unordered_map<uint16_t, Rle> EncodeLabels(const cv::Mat& labels) {
    BERRYSYNTH_CHECK(labels.type() == CV_16U);
    // Transposed, the column-major scan reads memory in order; one pass for all the labels took
    // the 640x480 map of 20 fruit from 7.6 ms (a pass per label) to 0.23 (berrysynth_micro_bench).
    cv::Mat columns;
    cv::transpose(labels, columns);
    const uint16_t* p = columns.ptr<uint16_t>();
    const uint32_t n = static_cast<uint32_t>(labels.total());
    struct Open {
        Rle rle;
        uint32_t since = 0;  // where the label's current run (of zeros or of ones) began
    };
    std::unordered_map<uint16_t, Open> open;
    const auto end_run = [](Open& o, uint32_t k) {
        o.rle.counts.push_back(k - o.since);
        o.since = k;
    };
    uint16_t previous = 0;
    for (uint32_t k = 0; k < n; ++k) {
        const uint16_t v = p[k];
        if (v == previous) continue;
        if (previous != 0) end_run(open[previous], k);  // its ones end
        if (v != 0) end_run(open.try_emplace(v, Open{Rle{labels.rows, labels.cols, {}}}).first->second, k);  // its zeros end
        previous = v;
    }
    std::unordered_map<uint16_t, Rle> out;
    for (auto& [v, o] : open) {
        end_run(o, n);
        out.emplace(v, std::move(o.rle));
    }
    return out;
}

Rle EncodeLabel(const cv::Mat& labels, uint16_t value) {
    BERRYSYNTH_CHECK(value != 0);
    std::unordered_map<uint16_t, Rle> masks = EncodeLabels(labels);
    const auto it = masks.find(value);
    return it != masks.end() ? std::move(it->second) : Rle{labels.rows, labels.cols, {static_cast<uint32_t>(labels.total())}};
}

Rle EncodeMask(const cv::Mat& mask) {
    BERRYSYNTH_CHECK(mask.type() == CV_8U);
    return EncodeWith(mask.rows, mask.cols, [&](int y, int x) { return mask.at<uint8_t>(y, x) != 0; });
}

cv::Mat Decode(const Rle& rle) {
    cv::Mat mask(rle.height, rle.width, CV_8U, cv::Scalar(0));
    int64_t k = 0;
    for (size_t i = 0; i < rle.counts.size(); ++i) {
        if (i % 2 == 1) {
            for (int64_t j = k; j < k + rle.counts[i]; ++j) {
                mask.at<uint8_t>(static_cast<int>(j % rle.height), static_cast<int>(j / rle.height)) = 1;
            }
        }
        k += rle.counts[i];
    }
    return mask;
}

std::string ToCompressedString(const std::vector<uint32_t>& counts) {
    std::string s;
    for (size_t i = 0; i < counts.size(); ++i) {
        int64_t x = counts[i];
        if (i > 2) x -= counts[i - 2];  // maskApi.c: delta against the run two places back
        bool more = true;
        while (more) {
            char c = static_cast<char>(x & 0x1f);
            x >>= 5;  // arithmetic shift: x may be negative
            more = (c & 0x10) ? x != -1 : x != 0;
            if (more) c |= 0x20;
            s.push_back(static_cast<char>(c + 48));
        }
    }
    return s;
}

std::optional<Rle> FromCompressedString(const std::string& s, int height, int width) {
    if (height < 0 || width < 0) return std::nullopt;
    Rle rle{height, width, {}};
    const int64_t total = static_cast<int64_t>(height) * width;
    int64_t sum = 0;
    size_t p = 0;
    while (p < s.size()) {
        int64_t x = 0;
        int k = 0;
        bool more = true;
        while (more) {
            // A count is 32 bits, its delta 34 with the sign: 7 characters of 5 bits. More would
            // shift past 64 bits (found by tools/fuzz).
            if (p >= s.size() || k >= 35) return std::nullopt;
            const int c = static_cast<unsigned char>(s[p]) - 48;
            if (c < 0 || c > 63) return std::nullopt;
            x |= static_cast<int64_t>(c & 0x1f) << k;
            more = c & 0x20;
            ++p;
            k += 5;
            if (!more && (c & 0x10)) x |= static_cast<int64_t>(-1) << k;
        }
        const size_t i = rle.counts.size();
        if (i > 2) x += rle.counts[i - 2];
        if (x < 0 || x > total) return std::nullopt;
        rle.counts.push_back(static_cast<uint32_t>(x));
        sum += x;
        if (sum > total) return std::nullopt;
    }
    if (sum != total) return std::nullopt;
    return rle;
}

}  // namespace berrysynth::exporters
