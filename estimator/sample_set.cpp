#include "estimator/sample_set.h"

#include <chrono>
#include <opencv2/imgcodecs.hpp>

#include "estimator/angle_metrics.h"
#include "estimator/crop.h"
#include "exporters/coco_json.h"
#include "scene/error.h"
#include "scene/orientation.h"
#include "scene/parallel.h"

namespace berrysynth::estimator {
namespace {

namespace fs = std::filesystem;

cv::Mat ReadImage(const fs::path& path, int flags, int expected_type) {
    cv::Mat image = cv::imread(path.string(), flags);
    if (image.empty()) ThrowIo(path.string() + ": cannot read the image (missing or corrupt)");
    if (image.type() != expected_type) {
        ThrowBadInput(path.string() +
                      ": unexpected pixel format (DATASET.md: rgb 8-bit 3 channels, "
                      "depth and instances 16-bit 1 channel)");
    }
    return image;
}

struct FrameSamples {
    std::vector<Sample> samples;
    std::vector<float> pixels;
    std::vector<uint8_t> masks;
};

FrameSamples LoadFrame(const fs::path& dir, const exporters::FrameRecord& frame,
                       const std::vector<const exporters::AnnotationRecord*>& fruit,
                       const ModelConfig& config) {
    FrameSamples out;
    if (fruit.empty()) return out;
    const bool rgbd = config.modality == Modality::kRgbd;
    const cv::Mat bgr = ReadImage(dir / frame.image.file_name, cv::IMREAD_COLOR, CV_8UC3);
    cv::Mat depth_m;
    const cv::Mat instances =
        ReadImage(dir / frame.image.instances_file_name, cv::IMREAD_UNCHANGED, CV_16UC1);
    if (rgbd && frame.image.depth_alignment != "aligned_to_color") {
        ThrowBadInput((dir / frame.image.depth_file_name).string() +
                      ": rgbd needs depth on the colour grid; render with sensor.depth_alignment: "
                      "aligned_to_color");
    }
    if (rgbd) {
        depth_m = DepthToMetres(
            ReadImage(dir / frame.image.depth_file_name, cv::IMREAD_UNCHANGED, CV_16UC1),
            frame.image.depth_unit_m);
    }
    if (instances.size() != bgr.size() || (rgbd && depth_m.size() != bgr.size())) {
        ThrowBadInput((dir / frame.image.file_name).string() +
                      ": rgb, depth and instances differ in size");
    }
    const size_t floats = static_cast<size_t>(ChannelCount(config.modality)) *
                          config.crop.input_size_px * config.crop.input_size_px;
    const size_t mask_bytes =
        static_cast<size_t>(config.crop.input_size_px) * config.crop.input_size_px;
    out.pixels.resize(fruit.size() * floats);
    out.masks.resize(fruit.size() * mask_bytes);
    for (size_t k = 0; k < fruit.size(); ++k) {
        const exporters::AnnotationRecord& a = *fruit[k];
        Sample s;
        s.image_id = frame.image.id;
        s.annotation_id = a.id;
        s.frame_index = frame.image.frame_index;
        s.bbox = a.bbox;
        s.stem_to_tip = Eigen::Vector3d(a.fruit->stem_to_tip[0], a.fruit->stem_to_tip[1],
                                        a.fruit->stem_to_tip[2])
                            .normalized();
        s.azimuth_deg = scene::AzimuthDeg(s.stem_to_tip);
        s.elevation_deg = scene::ElevationDeg(s.stem_to_tip);
        s.visib_fract = a.visib_fract;
        const CropWindow window = SquareCropWindow(a.bbox, config.crop.margin);
        if (config.ray_frame)
            s.ray_from_camera = RayFromCamera(frame.image.camera, window.Centre());
        const std::optional<double> reference =
            rgbd ? MedianReferenceDepthM(depth_m, &instances, a.instance_id, a.bbox) : std::nullopt;
        CropToChw(MakeCrop(bgr, depth_m, reference, window, config),
                  out.pixels.data() + k * floats);
        const cv::Mat mask =
            MakeMaskCrop(instances, a.instance_id, window, config.crop.input_size_px);
        std::copy(mask.begin<uint8_t>(), mask.end<uint8_t>(),
                  out.masks.begin() + static_cast<std::ptrdiff_t>(k * mask_bytes));
        out.samples.push_back(s);
    }
    return out;
}

}  // namespace

cv::Mat SampleSet::CropImage(size_t i) const {
    const int n = config.crop.input_size_px, c = Channels();
    std::vector<cv::Mat> planes;
    for (int k = 0; k < c; ++k) {
        planes.push_back(cv::Mat(n, n, CV_32F, const_cast<float*>(Pixels(i)) + k * n * n).clone());
    }
    cv::Mat out;
    cv::merge(planes, out);
    return out;
}

void CropToChw(const cv::Mat& crop, float* out) {
    BERRYSYNTH_CHECK(crop.depth() == CV_32F && crop.isContinuous());
    const int c = crop.channels();
    const int pixels = crop.rows * crop.cols;
    const float* in = crop.ptr<float>();
    for (int p = 0; p < pixels; ++p) {
        for (int k = 0; k < c; ++k) out[k * pixels + p] = in[p * c + k];
    }
}

SampleSet LoadSampleSet(const fs::path& dataset_dir, const ModelConfig& config,
                        const SampleFilter& filter, int threads, LoadStats* stats) {
    const auto start = std::chrono::steady_clock::now();
    const exporters::Dataset dataset = exporters::ReadDataset(dataset_dir);
    LoadStats local;
    LoadStats& st = stats ? *stats : local;
    st = LoadStats{};
    st.frames = static_cast<int64_t>(dataset.frames.size());
    st.unfinished = dataset.unfinished;
    std::vector<std::vector<const exporters::AnnotationRecord*>> fruit(dataset.frames.size());
    for (size_t f = 0; f < dataset.frames.size(); ++f) {
        for (const exporters::AnnotationRecord& a : dataset.frames[f].annotations) {
            if (!a.fruit) continue;
            ++st.fruit;
            if (a.visib_fract < filter.min_visib_fract) {
                ++st.dropped_visibility;
            } else if (a.area < filter.min_area_px) {
                ++st.dropped_area;
            } else {
                fruit[f].push_back(&a);
            }
        }
    }

    std::vector<FrameSamples> per_frame(dataset.frames.size());
    scene::ParallelFor(dataset.frames.size(), threads, [&](size_t f) {
        per_frame[f] = LoadFrame(dataset_dir, dataset.frames[f], fruit[f], config);
    });

    SampleSet set;
    set.config = config;
    if (!dataset.frames.empty()) set.camera = dataset.frames.front().image.camera;
    for (FrameSamples& fs : per_frame) {
        set.samples.insert(set.samples.end(), fs.samples.begin(), fs.samples.end());
        set.pixels.insert(set.pixels.end(), fs.pixels.begin(), fs.pixels.end());
        set.masks.insert(set.masks.end(), fs.masks.begin(), fs.masks.end());
        fs = FrameSamples{};
    }
    st.kept = static_cast<int64_t>(set.samples.size());
    st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return set;
}

}  // namespace berrysynth::estimator
