#include "estimator/sample_set.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "estimator/angle_metrics.h"
#include "estimator/crop.h"
#include "exporters/coco_json.h"
#include "scene/error.h"
#include "scene/orientation.h"
#include "scene/parallel.h"
#include "scene/rng.h"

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
                       const ModelConfig& config, const BoxOptions& boxes) {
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
    const cv::Mat* mask_reference =
        boxes.depth_reference == DepthReference::kFruitMask ? &instances : nullptr;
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
        const std::array<double, 4> box =
            JitterBox(a.bbox, boxes.jitter, boxes.jitter_seed, a.id);
        const BoxCrop crop = CropBox(bgr, depth_m, mask_reference, a.instance_id, box,
                                     frame.image.camera, config, s, out.pixels.data() + k * floats);
        const cv::Mat mask =
            MakeMaskCrop(instances, a.instance_id, crop.window, config.crop.input_size_px);
        std::copy(mask.begin<uint8_t>(), mask.end<uint8_t>(),
                  out.masks.begin() + static_cast<std::ptrdiff_t>(k * mask_bytes));
        out.samples.push_back(s);
    }
    return out;
}

}  // namespace

std::string DepthReferenceName(DepthReference reference) {
    return reference == DepthReference::kBox ? "box" : "mask";
}

DepthReference ParseDepthReference(const std::string& name) {
    return name == "mask" ? DepthReference::kFruitMask : DepthReference::kBox;
}

std::array<double, 4> JitterBox(const std::array<int, 4>& bbox, double fraction, uint64_t seed,
                                int64_t annotation_id) {
    BERRYSYNTH_CHECK(fraction >= 0 && fraction < 0.5);
    std::array<double, 4> out = {static_cast<double>(bbox[0]), static_cast<double>(bbox[1]),
                                 static_cast<double>(bbox[2]), static_cast<double>(bbox[3])};
    if (fraction == 0) return out;
    scene::Rng rng(scene::FrameSeed(seed, annotation_id));
    const double left = rng.Uniform(-1, 1), right = rng.Uniform(-1, 1);
    const double top = rng.Uniform(-1, 1), bottom = rng.Uniform(-1, 1);
    out[0] += fraction * left * bbox[2];
    out[2] += fraction * (right - left) * bbox[2];  // > 0: each edge moves under half the width
    out[1] += fraction * top * bbox[3];
    out[3] += fraction * (bottom - top) * bbox[3];
    return out;
}

BoxCrop CropBox(const cv::Mat& bgr8, const cv::Mat& depth_m, const cv::Mat* instances,
                int instance_id, const std::array<double, 4>& bbox,
                const scene::CameraIntrinsics& camera, const ModelConfig& config, Sample& sample,
                float* chw) {
    BoxCrop out;
    out.window = SquareCropWindow(bbox, config.crop.margin);
    if (config.ray_frame) sample.ray_from_camera = RayFromCamera(camera, out.window.Centre());
    std::optional<double> reference;
    if (config.modality == Modality::kRgbd) {
        const std::array<int, 4> pixels = {static_cast<int>(std::lround(bbox[0])),
                                           static_cast<int>(std::lround(bbox[1])),
                                           std::max(1, static_cast<int>(std::lround(bbox[2]))),
                                           std::max(1, static_cast<int>(std::lround(bbox[3])))};
        reference = MedianReferenceDepthM(depth_m, instances, instance_id, pixels);
    }
    out.depth_reference = reference.has_value();
    CropToChw(MakeCrop(bgr8, depth_m, reference, out.window, config), chw);
    return out;
}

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

void AppendSampleSet(SampleSet& set, SampleSet&& more) {
    if (set.samples.empty()) {
        set = std::move(more);
        return;
    }
    BERRYSYNTH_CHECK(more.config.modality == set.config.modality &&
                     more.config.crop.input_size_px == set.config.crop.input_size_px);
    int64_t next_frame = 0;
    for (const Sample& s : set.samples) next_frame = std::max(next_frame, s.frame_index + 1);
    const bool masks = !set.masks.empty() && !more.masks.empty();
    for (Sample& s : more.samples) {
        s.frame_index += next_frame;
        set.samples.push_back(s);
    }
    set.pixels.insert(set.pixels.end(), more.pixels.begin(), more.pixels.end());
    if (masks) {
        set.masks.insert(set.masks.end(), more.masks.begin(), more.masks.end());
    } else {
        set.masks.clear();
    }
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
                        const SampleFilter& filter, const BoxOptions& boxes, int threads,
                        LoadStats* stats) {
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
        per_frame[f] = LoadFrame(dataset_dir, dataset.frames[f], fruit[f], config, boxes);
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
