#include "estimator/trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <set>
#include <sstream>

#include <ATen/CPUGeneratorImpl.h>

#include "estimator/network.h"
#include "scene/error.h"

namespace berrysynth::estimator {
namespace {

namespace F = torch::nn::functional;
namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

}  // namespace

torch::Tensor AugmentBatch(const torch::Tensor& x, const torch::Tensor& mask,
                           const Augmentation& a) {
    const int64_t n = x.size(0), s = x.size(2);
    const auto uniform = [&](std::vector<int64_t> shape, double half_width) {
        return (torch::rand(shape) * 2 - 1) * half_width;
    };
    // Back to [0, 1] sRGB (crop.h normalisation), colour changes, forward again.
    torch::Tensor colour = x.slice(1, 0, 3) * 0.25 + 0.5;
    if (mask.defined() && a.background > 0) {
        const torch::Tensor from = torch::rand({n, 3, 1, 1}), to = torch::rand({n, 3, 1, 1});
        const torch::Tensor angle = torch::rand({n, 1, 1, 1}) * 2 * std::numbers::pi;
        const torch::Tensor ramp_u = torch::linspace(-1, 1, s).view({1, 1, 1, s});
        const torch::Tensor ramp_v = torch::linspace(-1, 1, s).view({1, 1, s, 1});
        const torch::Tensor t =
            ((torch::cos(angle) * ramp_u + torch::sin(angle) * ramp_v) / 2 + 0.5).clamp(0, 1);
        const torch::Tensor painted = from + (to - from) * t + torch::randn({n, 3, s, s}) * 0.04;
        const torch::Tensor repaint =
            (torch::rand({n, 1, 1, 1}) < a.background).to(torch::kFloat32) * (1 - mask);
        colour = colour * (1 - repaint) + painted * repaint;
    }
    colour =
        colour * (1 + uniform({n, 1, 1, 1}, a.brightness)) * (1 + uniform({n, 3, 1, 1}, a.hue));
    colour = colour + torch::randn_like(colour) * a.noise;
    colour = (colour.clamp(0, 1) - 0.5) / 0.25;
    torch::Tensor out = x.size(1) > 3 ? torch::cat({colour, x.slice(1, 3)}, 1) : colour;
    if (a.jitter > 0) {
        const torch::Tensor scale = 1 + uniform({n}, a.jitter);
        const torch::Tensor shift = uniform({n, 2}, 2 * a.jitter);  // grid units: 2 = one side
        torch::Tensor theta = torch::zeros({n, 2, 3});
        theta.select(2, 0).select(1, 0).copy_(scale);
        theta.select(2, 1).select(1, 1).copy_(scale);
        theta.select(2, 2).copy_(shift);
        const torch::Tensor grid = F::affine_grid(theta, out.sizes(), false);
        const torch::Tensor c = F::grid_sample(out.slice(1, 0, 3), grid,
                                               F::GridSampleFuncOptions()
                                                   .mode(torch::kBilinear)
                                                   .padding_mode(torch::kZeros)
                                                   .align_corners(false));
        if (out.size(1) > 3) {
            // Nearest for depth: blending would mix holes (0) into valid depth.
            const torch::Tensor d = F::grid_sample(out.slice(1, 3), grid,
                                                   F::GridSampleFuncOptions()
                                                       .mode(torch::kNearest)
                                                       .padding_mode(torch::kZeros)
                                                       .align_corners(false));
            out = torch::cat({c, d}, 1);
        } else {
            out = c;
        }
    }
    return out.contiguous();
}

namespace {

struct Split {
    std::vector<int64_t> train, val;
};

// Frames, not crops, are split: berries of one frame share its light and background.
Split SplitByFrame(const SampleSet& set, double val_split, uint64_t seed) {
    std::vector<int64_t> frames;
    for (const Sample& s : set.samples) frames.push_back(s.frame_index);
    std::sort(frames.begin(), frames.end());
    frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
    if (frames.size() < 2) {
        ThrowBadInput(
            "the training set has " + std::to_string(frames.size()) +
            " frame(s) with usable fruit; at least 2 are needed to hold out a validation split");
    }
    std::mt19937_64 rng(seed);
    std::shuffle(frames.begin(), frames.end(), rng);
    const size_t val_frames = std::clamp<size_t>(
        static_cast<size_t>(std::llround(val_split * frames.size())), 1, frames.size() - 1);
    const std::set<int64_t> val(frames.begin(),
                                frames.begin() + static_cast<std::ptrdiff_t>(val_frames));
    Split split;
    for (size_t i = 0; i < set.samples.size(); ++i) {
        (val.count(set.samples[i].frame_index) ? split.val : split.train)
            .push_back(static_cast<int64_t>(i));
    }
    return split;
}

std::vector<torch::Tensor> CopyState(OrientationNet& net) {
    std::vector<torch::Tensor> state;
    for (const torch::Tensor& p : net->parameters()) state.push_back(p.detach().clone());
    for (const torch::Tensor& b : net->buffers()) state.push_back(b.detach().clone());
    return state;
}

void SetLearningRate(torch::optim::Adam& optimizer, double learning_rate) {
    for (auto& group : optimizer.param_groups())
        static_cast<torch::optim::AdamOptions&>(group.options()).lr(learning_rate);
}

void RestoreState(OrientationNet& net, const std::vector<torch::Tensor>& state) {
    torch::NoGradGuard no_grad;
    size_t k = 0;
    for (torch::Tensor& p : net->parameters()) p.copy_(state[k++]);
    for (torch::Tensor& b : net->buffers()) b.copy_(state[k++]);
}

// Everything the epoch loop carries from one epoch to the next, so that a checkpoint of it
// continues as the uninterrupted run would.
struct LoopState {
    int epoch = 0, best_epoch = 0, since_best = 0, since_lr = 0;
    double learning_rate = 0;
    double best_val_loss = std::numeric_limits<double>::infinity(), best_val_mean_deg = 0;
    double seconds = 0;  // training time of the epochs so far, for ModelInfo::train_seconds
    std::vector<int64_t> order;  // shuffled in place every epoch
    std::mt19937_64 order_rng;
    std::vector<torch::Tensor> best_state;
};

// FNV-1a over `bytes` bytes, continuing from `hash`.
uint64_t Fnv1a(const void* data, size_t bytes, uint64_t hash) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < bytes; ++i) hash = (hash ^ p[i]) * 0x100000001b3ULL;
    return hash;
}

// What a checkpoint must have been made with to be continued: the network, the options that
// steer the loop, and the set (its crops, labels and ids).
json Fingerprint(const ModelConfig& c, const TrainOptions& o, const SampleSet& set) {
    uint64_t hash = 0xcbf29ce484222325ULL;
    hash = Fnv1a(set.pixels.data(), set.pixels.size() * sizeof(float), hash);
    for (const Sample& s : set.samples) {
        hash = Fnv1a(&s.annotation_id, sizeof s.annotation_id, hash);
        hash = Fnv1a(&s.frame_index, sizeof s.frame_index, hash);
        hash = Fnv1a(s.stem_to_tip.data(), 3 * sizeof(double), hash);
    }
    const Augmentation& a = o.augmentation;
    return {{"modality", ModalityName(c.modality)}, {"input_size", c.crop.input_size_px},
            {"margin", c.crop.margin}, {"depth_scale_m", c.crop.depth_scale_m},
            {"depth_clamp", c.crop.depth_clamp}, {"width", c.width},
            {"batch_norm", c.batch_norm}, {"dropout", c.dropout}, {"ray_frame", c.ray_frame},
            {"mirror", c.mirror},
            {"epochs", o.max_epochs}, {"batch_size", o.batch_size}, {"lr", o.learning_rate},
            {"val_split", o.val_split}, {"patience", o.patience}, {"lr_patience", o.lr_patience},
            {"seed", o.seed},
            {"augment", a.enabled ? json{a.brightness, a.hue, a.noise, a.jitter, a.background}
                                  : json(false)},
            {"samples", set.samples.size()}, {"set_hash", std::to_string(hash)}};
}

void SaveCheckpoint(const fs::path& path, OrientationNet& net, torch::optim::Adam& optimizer,
                    const LoopState& st, const json& fingerprint) {
    torch::serialize::OutputArchive archive;
    try {
        torch::serialize::OutputArchive net_archive, optimizer_archive;
        net->save(net_archive);
        archive.write("net", net_archive);
        optimizer.save(optimizer_archive);
        archive.write("optimizer", optimizer_archive);
        for (size_t k = 0; k < st.best_state.size(); ++k)
            archive.write("best_" + std::to_string(k), st.best_state[k]);
        archive.write("torch_generator", at::detail::getDefaultCPUGenerator().get_state());
        std::ostringstream order_rng;
        order_rng << st.order_rng;
        const json state = {{"fingerprint", fingerprint},
                            {"epoch", st.epoch},
                            {"best_epoch", st.best_epoch},
                            {"since_best", st.since_best},
                            {"since_lr", st.since_lr},
                            {"learning_rate", st.learning_rate},
                            {"best_val_loss", st.best_val_loss},
                            {"best_val_mean_deg", st.best_val_mean_deg},
                            {"seconds", st.seconds},
                            {"order", st.order},
                            {"order_rng", order_rng.str()}};
        archive.write("state", c10::IValue(state.dump()));
    } catch (const c10::Error& e) {
        ThrowIo(path.string() + ": cannot write the checkpoint: " + e.what_without_backtrace());
    }
    SaveArchive(archive, path, "checkpoint");
}

// Restores `net`, `optimizer`, torch's generator and `st` from the checkpoint at `path`.
void LoadCheckpoint(const fs::path& path, OrientationNet& net, torch::optim::Adam& optimizer,
                    LoopState& st, const json& fingerprint) {
    json state;
    try {
        torch::serialize::InputArchive archive, net_archive, optimizer_archive;
        archive.load_from(path.string());
        c10::IValue text;
        archive.read("state", text);
        state = json::parse(text.toStringRef());
        const json& made_with = state.at("fingerprint");
        for (const auto& item : fingerprint.items()) {
            const json was = made_with.contains(item.key()) ? made_with[item.key()] : json();
            if (was != item.value()) {
                ThrowBadInput(path.string() + ": the checkpoint was made with " + item.key() +
                              " " + was.dump() + ", this training has " + item.value().dump() +
                              "; resume with the same dataset and options");
            }
        }
        archive.read("net", net_archive);
        net->load(net_archive);
        archive.read("optimizer", optimizer_archive);
        optimizer.load(optimizer_archive);
        for (size_t k = 0; k < st.best_state.size(); ++k)
            archive.read("best_" + std::to_string(k), st.best_state[k]);
        torch::Tensor generator;
        archive.read("torch_generator", generator);
        at::Generator torch_generator = at::detail::getDefaultCPUGenerator();  // shares it
        torch_generator.set_state(generator);
        st.epoch = state.at("epoch").get<int>();
        st.best_epoch = state.at("best_epoch").get<int>();
        st.since_best = state.at("since_best").get<int>();
        st.since_lr = state.at("since_lr").get<int>();
        st.learning_rate = state.at("learning_rate").get<double>();
        st.best_val_loss = state.at("best_val_loss").get<double>();
        st.best_val_mean_deg = state.at("best_val_mean_deg").get<double>();
        st.seconds = state.at("seconds").get<double>();
        st.order = state.at("order").get<std::vector<int64_t>>();
        std::istringstream order_rng(state.at("order_rng").get<std::string>());
        order_rng >> st.order_rng;
        if (!order_rng) throw std::runtime_error("bad order_rng");
    } catch (const c10::Error& e) {
        ThrowBadInput(path.string() + ": cannot read the checkpoint: " +
                      e.what_without_backtrace());
    } catch (const json::exception& e) {
        ThrowBadInput(path.string() + ": bad checkpoint state: " + e.what());
    } catch (const std::runtime_error& e) {
        if (dynamic_cast<const Error*>(&e)) throw;
        ThrowBadInput(path.string() + ": bad checkpoint state: " + e.what());
    }
}

}  // namespace

int Train(OrientationModel& model, const SampleSet& set, const TrainOptions& options,
           const std::function<void(const EpochReport&)>& on_epoch) {
    BERRYSYNTH_CHECK(options.max_epochs >= 1 && options.batch_size >= 1 &&
                     options.learning_rate > 0);
    BERRYSYNTH_CHECK(options.val_split > 0 && options.val_split < 1);
    BERRYSYNTH_CHECK(set.config.modality == model.config().modality &&
                     set.config.crop.input_size_px == model.config().crop.input_size_px);
    const Clock::time_point start = Clock::now();
    OrientationModel::Impl& impl = model.impl();
    OrientationNet& net = impl.net;
    const Split split = SplitByFrame(set, options.val_split, options.seed);
    const bool mirror = model.config().mirror;

    const int64_t n = static_cast<int64_t>(set.samples.size());
    const int64_t c = set.Channels(), s = set.config.crop.input_size_px;
    const torch::Tensor data =
        torch::from_blob(const_cast<float*>(set.pixels.data()), {n, c, s, s}, torch::kFloat32);
    torch::Tensor labels = torch::empty({n, 3}, torch::kFloat32);
    for (int64_t i = 0; i < n; ++i) {
        const Eigen::Vector3d t =
            (set.samples[i].ray_from_camera * set.samples[i].stem_to_tip).normalized();
        for (int k = 0; k < 3; ++k) labels[i][k] = static_cast<float>(t[k]);
    }
    const bool have_masks = set.masks.size() == static_cast<size_t>(n * s * s);
    const torch::Tensor masks =
        have_masks
            ? torch::from_blob(const_cast<uint8_t*>(set.masks.data()), {n, 1, s, s}, torch::kUInt8)
            : torch::Tensor();
    const torch::Tensor val_index = torch::tensor(split.val, torch::kInt64);
    const torch::Tensor val_x = data.index_select(0, val_index);
    const torch::Tensor val_y = labels.index_select(0, val_index);

    torch::manual_seed(options.seed + 1);  // augmentation and dropout draws
    LoopState st;
    st.learning_rate = options.learning_rate;
    torch::optim::Adam optimizer(net->parameters(), torch::optim::AdamOptions(st.learning_rate));
    st.order_rng.seed(options.seed + 2);
    st.order = split.train;
    st.best_state = CopyState(net);
    const json fingerprint =
        options.checkpoint.empty() ? json() : Fingerprint(model.config(), options, set);
    if (options.resume && fs::exists(options.checkpoint)) {
        LoadCheckpoint(options.checkpoint, net, optimizer, st, fingerprint);
        SetLearningRate(optimizer, st.learning_rate);
    }
    const int resumed_epochs = st.epoch;
    const double resumed_seconds = st.seconds;
    while (st.epoch < options.max_epochs && st.since_best < options.patience) {
        ++st.epoch;
        const Clock::time_point epoch_start = Clock::now();
        net->train();
        std::shuffle(st.order.begin(), st.order.end(), st.order_rng);
        double loss_sum = 0;
        for (size_t b = 0; b < st.order.size(); b += options.batch_size) {
            const size_t end = std::min(st.order.size(), b + options.batch_size);
            const torch::Tensor index = torch::tensor(
                std::vector<int64_t>(st.order.begin() + b, st.order.begin() + end),
                torch::kInt64);
            torch::Tensor x = data.index_select(0, index);
            torch::Tensor y = labels.index_select(0, index);
            torch::Tensor mask =
                have_masks ? masks.index_select(0, index).to(torch::kFloat32) : torch::Tensor();
            if (mirror) {  // each crop mirrored with probability 1/2, its label with it
                const torch::Tensor flip = torch::rand({x.size(0)}) < 0.5;
                x = torch::where(flip.view({-1, 1, 1, 1}), x.flip({3}), x);
                y = torch::where(flip.view({-1, 1}), MirrorOrientation(y), y);
                if (mask.defined())
                    mask = torch::where(flip.view({-1, 1, 1, 1}), mask.flip({3}), mask);
            }
            if (options.augmentation.enabled) x = AugmentBatch(x, mask, options.augmentation);
            optimizer.zero_grad();
            const torch::Tensor loss = OrientationLoss(net->forward(x), y);
            loss.backward();
            optimizer.step();
            loss_sum += loss.item<double>() * static_cast<double>(end - b);
        }
        const double train_seconds = SecondsSince(epoch_start);

        net->eval();
        double val_loss = 0, val_angle_sum = 0;
        {
            torch::NoGradGuard no_grad;
            for (int64_t b = 0; b < val_x.size(0); b += 256) {
                const int64_t end = std::min<int64_t>(val_x.size(0), b + 256);
                const torch::Tensor vx = val_x.slice(0, b, end);
                const torch::Tensor p =
                    mirror ? MirroredMean(NormaliseOrientation(net->forward(WithMirrors(vx))))
                           : NormaliseOrientation(net->forward(vx));
                const torch::Tensor cosine = (p * val_y.slice(0, b, end)).sum(1).clamp(-1, 1);
                val_loss += ((1 - cosine) / 2).sum().item<double>();
                val_angle_sum += torch::acos(cosine.to(torch::kFloat64)).sum().item<double>();
            }
        }
        val_loss /= static_cast<double>(split.val.size());
        const double val_mean_deg =
            val_angle_sum / static_cast<double>(split.val.size()) * 180 / std::numbers::pi;

        EpochReport report;
        report.epoch = st.epoch;
        report.max_epochs = options.max_epochs;
        report.train_loss = loss_sum / static_cast<double>(st.order.size());
        report.val_loss = val_loss;
        report.val_mean_deg = val_mean_deg;
        report.learning_rate = st.learning_rate;
        report.train_samples_per_s = static_cast<double>(st.order.size()) / train_seconds;
        if (val_loss < st.best_val_loss) {
            st.best_val_loss = val_loss;
            st.best_val_mean_deg = val_mean_deg;
            st.best_epoch = st.epoch;
            st.best_state = CopyState(net);
            st.since_best = st.since_lr = 0;
            report.best = true;
        } else {
            ++st.since_best;
            if (options.lr_patience > 0 && ++st.since_lr >= options.lr_patience) {
                st.learning_rate /= 2;
                SetLearningRate(optimizer, st.learning_rate);
                st.since_lr = 0;
            }
        }
        st.seconds += SecondsSince(epoch_start);
        if (!options.checkpoint.empty())
            SaveCheckpoint(options.checkpoint, net, optimizer, st, fingerprint);
        report.seconds = SecondsSince(epoch_start);
        if (on_epoch) on_epoch(report);
    }
    RestoreState(net, st.best_state);
    net->eval();
    impl.Invalidate();

    ModelInfo& info = model.info();
    info.coverage = Coverage{};
    for (int64_t i : split.train)
        info.coverage.Add(set.samples[i].azimuth_deg, set.samples[i].elevation_deg);
    info.camera = set.camera;
    info.train_samples = static_cast<int64_t>(split.train.size());
    info.val_samples = static_cast<int64_t>(split.val.size());
    info.epochs_run = st.epoch;
    info.best_epoch = st.best_epoch;
    info.best_val_loss = st.best_val_loss;
    info.best_val_mean_deg = st.best_val_mean_deg;
    // A resumed training: the checkpointed epochs' time plus this run's.
    info.train_seconds = resumed_seconds + SecondsSince(start);
    return resumed_epochs;
}

}  // namespace berrysynth::estimator
