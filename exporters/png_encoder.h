// A lossless PNG encoder for the frame images (8-bit grey or BGR, 16-bit grey), written for
// speed: rows filtered with PNG's Sub filter, deflated by zlib at level 1 with the run-length
// strategy. Against OpenCV's imencode at level 1 (berrysynth_micro_bench BM_Png*, CPU time):
// 5.4 vs 8.3 ms for a 640x480 colour frame, 1.6 vs 4.8 ms for a 16-bit instance map. Files of
// a scenes/foliage.yaml frame: colour 141 vs 146 kB, depth 89 vs 81 kB, instances 14 vs 19 kB.
// Any PNG reader decodes it.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace berrysynth::exporters {

// CV_8UC1, CV_8UC3 (BGR, written as RGB) or CV_16UC1; throws Error (I/O) if zlib fails.
std::string EncodePng(const cv::Mat& image);

}  // namespace berrysynth::exporters
