// libFuzzer target: the COCO RLE codec (exporters/rle.h). Bytes 0-3 are the mask's height and
// width (16 bits each), the rest the compressed string. A string that decodes must re-encode to
// the same mask, and Area and Bbox must agree with the decoded pixels.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "exporters/rle.h"

namespace {

void Require(bool ok) {
    if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace berrysynth::exporters;
    if (size < 4) return 0;
    const int height = data[0] | data[1] << 8;
    const int width = data[2] | data[3] << 8;
    const std::optional<Rle> rle =
        FromCompressedString(std::string(reinterpret_cast<const char*>(data + 4), size - 4), height, width);
    if (!rle) return 0;
    const int64_t area = rle->Area();
    Require(area >= 0 && area <= int64_t{height} * width);
    // Decoding allocates height * width bytes: only small, non-empty masks are decoded.
    if (height == 0 || width == 0 || int64_t{height} * width > (1 << 20)) return 0;
    const cv::Mat mask = Decode(*rle);
    Require(cv::countNonZero(mask) == area);
    const std::optional<cv::Rect> box = rle->Bbox();
    Require(box.has_value() == (area > 0));
    // The reference box from the pixel list: OpenCV 4.6's boundingRect of a narrow mask is
    // wrong (this target's first finding, crash-df1af4f1: a 5x3 mask).
    std::vector<cv::Point> pixels;
    if (box) cv::findNonZero(mask, pixels);
    if (box) Require(*box == cv::boundingRect(pixels));
    const Rle again = EncodeMask(mask);
    Require(cv::countNonZero(Decode(again) != mask) == 0);
    Require(FromCompressedString(ToCompressedString(again.counts), height, width) == again);
    return 0;
}
