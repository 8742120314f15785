// libtorch inside the estimator: the network, the loss and the model's private state. Included by
// estimator/*.cpp and the estimator's tests only; tools see orientation_model.h, which has no
// torch in it (libtorch headers cost 20 s of compile time per file and leak macros).
#pragma once

#include <torch/torch.h>

#include "estimator/model_config.h"
#include "estimator/orientation_model.h"
#include "estimator/trainer.h"

namespace berrysynth::estimator {

// VGG16's feature extractor (13 3x3 convolutions, blocks [2, 2, 3, 3, 3], 2x2 max-pool after
// each block) with channels round(width * {64, 128, 256, 512, 512}), optional BatchNorm after each
// convolution, then FC(hidden) - ReLU - FC(hidden) - ReLU - FC(3), hidden = round(width * 4096).
// forward() returns the raw 3-vector; the orientation is its normalisation.
class OrientationNetImpl : public torch::nn::Module {
  public:
    explicit OrientationNetImpl(const ModelConfig& config);
    torch::Tensor forward(torch::Tensor x);

    // A copy for inference with every BatchNorm folded into the convolution before it: the same
    // function in eval mode, one pass over memory fewer per layer.
    torch::nn::Sequential FusedFeatures() const;
    torch::nn::Sequential& features() { return features_; }
    torch::nn::Sequential& classifier() { return classifier_; }

  private:
    torch::nn::Sequential features_{nullptr};
    torch::nn::Sequential classifier_{nullptr};
};
TORCH_MODULE(OrientationNet);

// Channel counts of the five blocks and the hidden FC width for a width multiplier.
std::array<int64_t, 5> BlockChannels(double width);
int64_t HiddenWidth(double width);

// Mean over the batch of (1 - cos phi) / 2, phi the angle between raw / |raw| and the unit target.
// raw, target: [N, 3].
torch::Tensor OrientationLoss(const torch::Tensor& raw, const torch::Tensor& target);

// raw [N, 3] to unit vectors; a zero vector (never seen in practice) becomes +z.
torch::Tensor NormaliseOrientation(const torch::Tensor& raw);

// [N, 3] orientations of crops mirrored left-right (x.flip({3})): x negated in the network's
// frame (ModelConfig::mirror).
torch::Tensor MirrorOrientation(const torch::Tensor& v);
// x [N, C, S, S] and its mirror in one batch: torch::cat({x, x.flip({3})}), for MirroredMean.
torch::Tensor WithMirrors(const torch::Tensor& x);
// The prediction of a mirror model from the unit outputs [2N, 3] for WithMirrors(x): the
// normalised mean of each crop's output and its mirror's, mirrored back.
torch::Tensor MirroredMean(const torch::Tensor& both);

// Training crops [N, C, S, S] augmented as Augmentation says (trainer.h), drawing from torch's
// global generator. `mask`: [N, 1, S, S] float, 1 on the fruit, or an undefined tensor.
torch::Tensor AugmentBatch(const torch::Tensor& x, const torch::Tensor& mask,
                           const Augmentation& a);

// Writes `archive` to `path` through a temporary file and a rename, so that a stop never leaves
// half a file there; throws Error (I/O) "PATH: cannot write the WHAT: ...".
void SaveArchive(torch::serialize::OutputArchive& archive, const std::filesystem::path& path, const std::string& what);

struct OrientationModel::Impl {
    explicit Impl(const ModelConfig& config) : net(config) {}
    OrientationNet net;
    // Inference path, rebuilt whenever the weights change (Invalidate): fused features and the
    // classifier, in eval mode.
    torch::nn::Sequential fused_features{nullptr};
    torch::nn::Sequential fused_classifier{nullptr};
    void Invalidate() { fused_features = fused_classifier = nullptr; }
    torch::Tensor Infer(const torch::Tensor& x);
};

}  // namespace berrysynth::estimator
