// A lossless PNG encoder for the frame images (8-bit grey or BGR, 16-bit grey), written for
// speed: rows filtered with PNG's Sub filter, deflated by zlib at level 1 with the run-length
// strategy. It took about a third of OpenCV's imencode time at level 1 on the bench frames
// (berrysynth_micro_bench BM_Png*), with files of similar size. Any PNG reader decodes it.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace berrysynth::exporters {

// CV_8UC1, CV_8UC3 (BGR, written as RGB) or CV_16UC1; throws Error (I/O) if zlib fails.
std::string EncodePng(const cv::Mat& image);

}  // namespace berrysynth::exporters
