// Google Benchmark micro-benchmarks of the label maths that every frame pays for: COCO RLE
// encoding of an instance map, the compressed string both ways, decoding, and mask statistics
// (area and tight box from the runs). `build/bin/berrysynth_micro_bench`.
#include <benchmark/benchmark.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "exporters/png_encoder.h"
#include "exporters/rle.h"

namespace berrysynth::exporters {
namespace {

// A 640x480 instance map with 20 overlapping discs, like a cluttered frame.
cv::Mat InstanceMap() {
    cv::Mat ids = cv::Mat::zeros(480, 640, CV_16U);
    for (int i = 0; i < 20; ++i) {
        cv::circle(ids, {40 + (i * 97) % 560, 40 + (i * 61) % 400}, 25 + (i * 7) % 30, cv::Scalar(i + 1), cv::FILLED);
    }
    return ids;
}

void BM_EncodeLabel(benchmark::State& state) {
    const cv::Mat ids = InstanceMap();
    for (auto _ : state) benchmark::DoNotOptimize(EncodeLabel(ids, 7));
}
BENCHMARK(BM_EncodeLabel);

void BM_EncodeAllLabels(benchmark::State& state) {
    const cv::Mat ids = InstanceMap();
    for (auto _ : state) benchmark::DoNotOptimize(EncodeLabels(ids));
}
BENCHMARK(BM_EncodeAllLabels);

void BM_ToCompressedString(benchmark::State& state) {
    const Rle rle = EncodeLabel(InstanceMap(), 7);
    for (auto _ : state) benchmark::DoNotOptimize(ToCompressedString(rle.counts));
}
BENCHMARK(BM_ToCompressedString);

void BM_FromCompressedString(benchmark::State& state) {
    const Rle rle = EncodeLabel(InstanceMap(), 7);
    const std::string s = ToCompressedString(rle.counts);
    for (auto _ : state) benchmark::DoNotOptimize(FromCompressedString(s, rle.height, rle.width));
}
BENCHMARK(BM_FromCompressedString);

void BM_Decode(benchmark::State& state) {
    const Rle rle = EncodeLabel(InstanceMap(), 7);
    for (auto _ : state) benchmark::DoNotOptimize(Decode(rle));
}
BENCHMARK(BM_Decode);

void BM_AreaAndBbox(benchmark::State& state) {
    const Rle rle = EncodeLabel(InstanceMap(), 7);
    for (auto _ : state) {
        benchmark::DoNotOptimize(rle.Area());
        benchmark::DoNotOptimize(rle.Bbox());
    }
}
BENCHMARK(BM_AreaAndBbox);

// A smooth 640x480 colour image with the discs on it, like a rendered frame.
cv::Mat ColorFrame() {
    cv::Mat bgr(480, 640, CV_8UC3);
    for (int y = 0; y < bgr.rows; ++y) {
        for (int x = 0; x < bgr.cols; ++x) bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(x / 3, y / 2, (x + y) / 5);
    }
    const cv::Mat ids = InstanceMap();
    bgr.setTo(cv::Scalar(40, 40, 200), ids > 0);
    return bgr;
}

void BM_PngEncodeColor(benchmark::State& state) {
    const cv::Mat bgr = ColorFrame();
    for (auto _ : state) benchmark::DoNotOptimize(EncodePng(bgr));
}
BENCHMARK(BM_PngEncodeColor);

void BM_OpenCvPngLevel1Color(benchmark::State& state) {
    const cv::Mat bgr = ColorFrame();
    std::vector<uchar> out;
    for (auto _ : state) cv::imencode(".png", bgr, out, {cv::IMWRITE_PNG_COMPRESSION, 1});
}
BENCHMARK(BM_OpenCvPngLevel1Color);

void BM_PngEncodeInstances(benchmark::State& state) {
    const cv::Mat ids = InstanceMap();
    for (auto _ : state) benchmark::DoNotOptimize(EncodePng(ids));
}
BENCHMARK(BM_PngEncodeInstances);

void BM_OpenCvPngLevel1Instances(benchmark::State& state) {
    const cv::Mat ids = InstanceMap();
    std::vector<uchar> out;
    for (auto _ : state) cv::imencode(".png", ids, out, {cv::IMWRITE_PNG_COMPRESSION, 1});
}
BENCHMARK(BM_OpenCvPngLevel1Instances);

}  // namespace
}  // namespace berrysynth::exporters

BENCHMARK_MAIN();
