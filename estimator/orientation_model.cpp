#include "estimator/orientation_model.h"

#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "estimator/network.h"
#include "scene/error.h"

namespace berrysynth::estimator {
namespace {

namespace fs = std::filesystem;
namespace nn = torch::nn;
using nlohmann::json;

constexpr const char* kMetadataKey = "berrysynth_estimator_json";
// 2 added "mirror" (ModelConfig::mirror); a version-1 file is read as a model without it. An
// older berrysynth refuses version 2 rather than predict without the mirror mean.
constexpr int kModelFormatVersion = 2;

json CameraToJson(const scene::CameraIntrinsics& k) {
    return {{"name", k.name},
            {"width", k.width},
            {"height", k.height},
            {"fx", k.fx},
            {"fy", k.fy},
            {"cx", k.cx},
            {"cy", k.cy},
            {"distortion_model", scene::DistortionModelName(k.distortion)},
            {"distortion_coeffs", k.coeffs}};
}

scene::CameraIntrinsics CameraFromJson(const json& j) {
    scene::CameraIntrinsics k;
    k.name = j.at("name").get<std::string>();
    k.width = j.at("width").get<int>();
    k.height = j.at("height").get<int>();
    k.fx = j.at("fx").get<double>();
    k.fy = j.at("fy").get<double>();
    k.cx = j.at("cx").get<double>();
    k.cy = j.at("cy").get<double>();
    const auto model = scene::ParseDistortionModel(j.at("distortion_model").get<std::string>());
    if (!model) throw std::runtime_error("unknown distortion_model");
    k.distortion = *model;
    k.coeffs = j.at("distortion_coeffs").get<std::array<double, 5>>();
    return k;
}

json InfoToJson(const ModelInfo& info) {
    const ModelConfig& c = info.config;
    return {
        {"format_version", kModelFormatVersion},
        {"modality", ModalityName(c.modality)},
        {"input_size", c.crop.input_size_px},
        {"margin", c.crop.margin},
        {"depth_scale_m", c.crop.depth_scale_m},
        {"depth_clamp", c.crop.depth_clamp},
        {"width", c.width},
        {"batch_norm", c.batch_norm},
        {"dropout", c.dropout},
        {"ray_frame", c.ray_frame},
        {"mirror", c.mirror},
        {"min_visib_fract", info.filter.min_visib_fract},
        {"min_area_px", info.filter.min_area_px},
        {"coverage",
         {{"azimuth_bins", Coverage::kAzimuthBins},
          {"elevation_bins", Coverage::kElevationBins},
          {"counts", info.coverage.counts}}},
        {"camera", CameraToJson(info.camera)},
        {"dataset", info.dataset},
        {"init", info.init},
        {"seed", info.seed},
        {"train_samples", info.train_samples},
        {"val_samples", info.val_samples},
        {"epochs_run", info.epochs_run},
        {"best_epoch", info.best_epoch},
        {"best_val_loss", info.best_val_loss},
        {"best_val_mean_deg", info.best_val_mean_deg},
        {"train_seconds", info.train_seconds},
    };
}

ModelInfo InfoFromJson(const json& j) {
    const int version = j.at("format_version").get<int>();
    if (version != 1 && version != kModelFormatVersion) {
        throw std::runtime_error("model format_version " + j.at("format_version").dump() +
                                 " (this berrysynth reads 1 to " +
                                 std::to_string(kModelFormatVersion) + ")");
    }
    ModelInfo info;
    ModelConfig& c = info.config;
    c.modality = ParseModality(j.at("modality").get<std::string>());
    c.crop.input_size_px = j.at("input_size").get<int>();
    c.crop.margin = j.at("margin").get<double>();
    c.crop.depth_scale_m = j.at("depth_scale_m").get<double>();
    c.crop.depth_clamp = j.at("depth_clamp").get<double>();
    c.width = j.at("width").get<double>();
    c.batch_norm = j.at("batch_norm").get<bool>();
    c.dropout = j.at("dropout").get<double>();
    c.ray_frame = j.at("ray_frame").get<bool>();
    c.mirror = version >= 2 && j.at("mirror").get<bool>();
    info.filter.min_visib_fract = j.at("min_visib_fract").get<double>();
    info.filter.min_area_px = j.at("min_area_px").get<int64_t>();
    const json& cov = j.at("coverage");
    if (cov.at("azimuth_bins").get<int>() != Coverage::kAzimuthBins ||
        cov.at("elevation_bins").get<int>() != Coverage::kElevationBins) {
        throw std::runtime_error("coverage grid differs from this berrysynth's");
    }
    info.coverage.counts = cov.at("counts").get<std::vector<int64_t>>();
    if (info.coverage.counts.size() != Coverage::kAzimuthBins * Coverage::kElevationBins) {
        throw std::runtime_error("coverage has the wrong number of cells");
    }
    info.camera = CameraFromJson(j.at("camera"));
    info.dataset = j.at("dataset").get<std::string>();
    info.init = j.value("init", "");  // files before train --init lack it
    info.seed = j.at("seed").get<uint64_t>();
    info.train_samples = j.at("train_samples").get<int64_t>();
    info.val_samples = j.at("val_samples").get<int64_t>();
    info.epochs_run = j.at("epochs_run").get<int>();
    info.best_epoch = j.at("best_epoch").get<int>();
    info.best_val_loss = j.at("best_val_loss").get<double>();
    info.best_val_mean_deg = j.at("best_val_mean_deg").get<double>();
    info.train_seconds = j.at("train_seconds").get<double>();
    return info;
}

}  // namespace

// ---- network ----------------------------------------------------------------------------------

std::array<int64_t, 5> BlockChannels(double width) {
    std::array<int64_t, 5> out{};
    const std::array<int64_t, 5> vgg = {64, 128, 256, 512, 512};
    for (int b = 0; b < 5; ++b) out[b] = std::max<int64_t>(1, std::llround(vgg[b] * width));
    return out;
}

int64_t HiddenWidth(double width) { return std::max<int64_t>(3, std::llround(4096 * width)); }

OrientationNetImpl::OrientationNetImpl(const ModelConfig& config) {
    BERRYSYNTH_CHECK(config.crop.input_size_px >= 32 && config.crop.input_size_px % 32 == 0);
    BERRYSYNTH_CHECK(config.width > 0);
    const std::array<int, 5> convs_per_block = {2, 2, 3, 3, 3};
    const std::array<int64_t, 5> channels = BlockChannels(config.width);
    features_ = nn::Sequential();
    int64_t in = ChannelCount(config.modality);
    for (int b = 0; b < 5; ++b) {
        for (int k = 0; k < convs_per_block[b]; ++k) {
            // A convolution followed by BatchNorm needs no bias: BatchNorm's shift replaces it.
            features_->push_back(nn::Conv2d(
                nn::Conv2dOptions(in, channels[b], 3).padding(1).bias(!config.batch_norm)));
            if (config.batch_norm) features_->push_back(nn::BatchNorm2d(channels[b]));
            features_->push_back(nn::ReLU(nn::ReLUOptions(true)));
            in = channels[b];
        }
        features_->push_back(nn::MaxPool2d(nn::MaxPool2dOptions(2)));
    }
    const int64_t side = config.crop.input_size_px / 32;
    const int64_t hidden = HiddenWidth(config.width);
    classifier_ = nn::Sequential();
    classifier_->push_back(nn::Flatten());
    if (config.dropout > 0) classifier_->push_back(nn::Dropout(config.dropout));
    classifier_->push_back(nn::Linear(in * side * side, hidden));
    classifier_->push_back(nn::ReLU(nn::ReLUOptions(true)));
    if (config.dropout > 0) classifier_->push_back(nn::Dropout(config.dropout));
    classifier_->push_back(nn::Linear(hidden, hidden));
    classifier_->push_back(nn::ReLU(nn::ReLUOptions(true)));
    classifier_->push_back(nn::Linear(hidden, 3));
    register_module("features", features_);
    register_module("classifier", classifier_);
}

torch::Tensor OrientationNetImpl::forward(torch::Tensor x) {
    return classifier_->forward(features_->forward(x));
}

nn::Sequential OrientationNetImpl::FusedFeatures() const {
    torch::NoGradGuard no_grad;
    nn::Sequential out;
    const auto children = features_->children();
    for (size_t i = 0; i < children.size(); ++i) {
        if (children[i]->as<nn::ReLUImpl>() != nullptr) {
            out->push_back(nn::ReLU(nn::ReLUOptions(true)));
        } else if (const auto* pool = children[i]->as<nn::MaxPool2dImpl>()) {
            out->push_back(nn::MaxPool2d(pool->options));
        } else if (const auto* conv = children[i]->as<nn::Conv2dImpl>()) {
            const auto& o = conv->options;
            nn::Conv2d fused(nn::Conv2dOptions(o.in_channels(), o.out_channels(), o.kernel_size())
                                 .stride(o.stride())
                                 .padding(o.padding())
                                 .bias(true));
            torch::Tensor weight = conv->weight.detach().clone();
            torch::Tensor bias =
                conv->bias.defined() ? conv->bias.detach().clone() : torch::zeros({weight.size(0)});
            const auto* bn =
                i + 1 < children.size() ? children[i + 1]->as<nn::BatchNorm2dImpl>() : nullptr;
            if (bn != nullptr) {
                const torch::Tensor scale =
                    bn->weight / torch::sqrt(bn->running_var + bn->options.eps());
                weight = weight * scale.view({-1, 1, 1, 1});
                bias = (bias - bn->running_mean) * scale + bn->bias;
            }
            fused->weight.copy_(weight);
            fused->bias.copy_(bias);
            out->push_back(fused);
        } else {
            BERRYSYNTH_CHECK(children[i]->as<nn::BatchNorm2dImpl>() != nullptr);  // folded above
        }
    }
    out->eval();
    return out;
}

torch::Tensor NormaliseOrientation(const torch::Tensor& raw) {
    return raw / raw.norm(2, 1, true).clamp_min(1e-12);
}

torch::Tensor MirrorOrientation(const torch::Tensor& v) {
    return v * torch::tensor({-1.0f, 1.0f, 1.0f}, v.options()).view({1, 3});
}

torch::Tensor WithMirrors(const torch::Tensor& x) { return torch::cat({x, x.flip({3})}); }

torch::Tensor MirroredMean(const torch::Tensor& both) {
    const int64_t n = both.size(0) / 2;
    return NormaliseOrientation(both.slice(0, 0, n) + MirrorOrientation(both.slice(0, n)));
}

torch::Tensor OrientationLoss(const torch::Tensor& raw, const torch::Tensor& target) {
    const torch::Tensor cosine = (NormaliseOrientation(raw) * target).sum(1);
    return ((1 - cosine) / 2).mean();
}

torch::Tensor OrientationModel::Impl::Infer(const torch::Tensor& x) {
    if (!fused_features) {
        fused_features = net->FusedFeatures();
        fused_classifier = nn::Sequential(
            std::dynamic_pointer_cast<nn::SequentialImpl>(net->classifier()->clone()));
        fused_classifier->eval();
    }
    return NormaliseOrientation(fused_classifier->forward(fused_features->forward(x)));
}

// ---- model ------------------------------------------------------------------------------------

OrientationModel::OrientationModel(const ModelConfig& config, uint64_t seed) {
    torch::manual_seed(seed);
    impl_ = std::make_unique<Impl>(config);
    info_.config = config;
    info_.seed = seed;
}

OrientationModel::OrientationModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OrientationModel::OrientationModel(OrientationModel&&) noexcept = default;
OrientationModel& OrientationModel::operator=(OrientationModel&&) noexcept = default;
OrientationModel::~OrientationModel() = default;

int64_t OrientationModel::ParameterCount() const {
    int64_t n = 0;
    for (const torch::Tensor& p : impl_->net->parameters()) n += p.numel();
    return n;
}

void SaveArchive(torch::serialize::OutputArchive& archive, const fs::path& path, const std::string& what) {
    const fs::path tmp = path.string() + ".tmp";
    try {
        archive.save_to(tmp.string());
    } catch (const c10::Error& e) {
        ThrowIo(path.string() + ": cannot write the " + what + ": " + e.what_without_backtrace());
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) ThrowIo(path.string() + ": cannot write the " + what + ": " + ec.message());
}

void OrientationModel::Save(const fs::path& path) const {
    torch::serialize::OutputArchive archive;
    try {
        impl_->net->save(archive);
        archive.write(kMetadataKey, c10::IValue(InfoToJson(info_).dump()));
    } catch (const c10::Error& e) {
        ThrowIo(path.string() + ": cannot write the model: " + e.what_without_backtrace());
    }
    SaveArchive(archive, path, "model");
}

OrientationModel OrientationModel::Load(const fs::path& path) {
    if (!fs::is_regular_file(path)) ThrowBadInput(path.string() + ": no such model file");
    try {
        torch::serialize::InputArchive archive;
        archive.load_from(path.string());
        c10::IValue metadata;
        if (!archive.try_read(kMetadataKey, metadata) || !metadata.isString()) {
            ThrowBadInput(path.string() + ": not a berrysynth estimator model (no metadata)");
        }
        ModelInfo info = InfoFromJson(json::parse(metadata.toStringRef()));
        auto impl = std::make_unique<Impl>(info.config);
        impl->net->load(archive);
        impl->net->eval();
        OrientationModel model(std::move(impl));
        model.info_ = std::move(info);
        return model;
    } catch (const c10::Error& e) {
        ThrowBadInput(path.string() + ": cannot read the model: " + e.what_without_backtrace());
    } catch (const json::exception& e) {
        ThrowBadInput(path.string() + ": bad model metadata: " + e.what());
    } catch (const std::runtime_error& e) {
        if (dynamic_cast<const Error*>(&e)) throw;
        ThrowBadInput(path.string() + ": bad model metadata: " + e.what());
    }
}

std::vector<Eigen::Vector3d> OrientationModel::PredictNetworkFrame(const float* chw, size_t n,
                                                                   size_t batch_size) const {
    BERRYSYNTH_CHECK(batch_size >= 1);
    const int64_t c = ChannelCount(config().modality), s = config().crop.input_size_px;
    std::vector<Eigen::Vector3d> out(n);
    c10::InferenceMode inference;
    for (size_t start = 0; start < n; start += batch_size) {
        const int64_t count = static_cast<int64_t>(std::min(batch_size, n - start));
        const torch::Tensor x = torch::from_blob(const_cast<float*>(chw) + start * c * s * s,
                                                 {count, c, s, s}, torch::kFloat32);
        const torch::Tensor p = (config().mirror ? MirroredMean(impl_->Infer(WithMirrors(x)))
                                                 : impl_->Infer(x))
                                    .to(torch::kFloat64)
                                    .contiguous();
        const double* d = p.data_ptr<double>();
        for (int64_t i = 0; i < count; ++i)
            out[start + i] = Eigen::Vector3d(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
    }
    return out;
}

std::vector<Eigen::Vector3d> OrientationModel::Predict(const SampleSet& set,
                                                       size_t batch_size) const {
    BERRYSYNTH_CHECK(set.config.modality == config().modality &&
                     set.config.crop.input_size_px == config().crop.input_size_px);
    std::vector<Eigen::Vector3d> out =
        PredictNetworkFrame(set.pixels.data(), set.samples.size(), batch_size);
    for (size_t i = 0; i < out.size(); ++i)
        out[i] = (set.samples[i].ray_from_camera.transpose() * out[i]).normalized();
    return out;
}

// ---- coverage ---------------------------------------------------------------------------------

void Coverage::Add(double azimuth_deg, double elevation_deg) {
    ++counts[scene::ElevationBin(elevation_deg) * kAzimuthBins + scene::AzimuthBin(azimuth_deg)];
}

int64_t Coverage::Count(int azimuth_bin, int elevation_bin) const {
    return counts[elevation_bin * kAzimuthBins + azimuth_bin];
}

int64_t Coverage::Total() const {
    int64_t n = 0;
    for (int64_t c : counts) n += c;
    return n;
}

// ---- runtime ----------------------------------------------------------------------------------

void ConfigureRuntime(int threads) {
    static const bool malloc_configured = [] {
        mallopt(M_MMAP_THRESHOLD, 32 << 20);
        mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
        mallopt(M_TOP_PAD, 512 << 20);
        return true;
    }();
    (void)malloc_configured;
    SetTorchThreads(threads);
}

void SetTorchThreads(int threads) {
    BERRYSYNTH_CHECK(threads >= 1);
    if (at::get_num_threads() != threads) torch::set_num_threads(threads);
}

int TorchThreads() { return at::get_num_threads(); }

// ---- config names -----------------------------------------------------------------------------

std::string ModalityName(Modality modality) { return modality == Modality::kRgbd ? "rgbd" : "rgb"; }

Modality ParseModality(const std::string& name) {
    if (name == "rgb") return Modality::kRgb;
    if (name == "rgbd") return Modality::kRgbd;
    ThrowBadInput("unknown modality '" + name + "' (valid: rgb, rgbd)");
}

}  // namespace berrysynth::estimator
