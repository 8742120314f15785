#include "estimator/network.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "estimator/orientation_model.h"
#include "scene/error.h"
#include "tests/test_paths.h"

namespace berrysynth::estimator {
namespace {

ModelConfig SmallConfig(Modality modality, bool batch_norm) {
    ModelConfig c;
    c.modality = modality;
    c.crop.input_size_px = 64;
    c.width = 0.125;
    c.batch_norm = batch_norm;
    return c;
}

// Random crops in the SampleSet layout.
std::vector<float> RandomCrops(int n, const ModelConfig& c) {
    torch::manual_seed(99);
    const torch::Tensor t =
        torch::randn({n, ChannelCount(c.modality), c.crop.input_size_px, c.crop.input_size_px});
    return std::vector<float>(t.data_ptr<float>(), t.data_ptr<float>() + t.numel());
}

TEST(NetworkTest, LossAndGradientMatchHandValues) {
    // p1 = (1, 2, 2), |p1| = 3, t1 = z: cos 2/3, loss 1/6.
    // p2 = (3, 0, 4), |p2| = 5, t2 = x: cos 3/5, loss 1/5.
    // dL_i/dp = -(t / |p| - (p . t) p / |p|^3) / 2, and the batch mean halves each.
    torch::Tensor raw =
        torch::tensor({{1.0, 2.0, 2.0}, {3.0, 0.0, 4.0}}, torch::kFloat64).requires_grad_(true);
    const torch::Tensor target = torch::tensor({{0.0, 0.0, 1.0}, {1.0, 0.0, 0.0}}, torch::kFloat64);
    const torch::Tensor loss = OrientationLoss(raw, target);
    EXPECT_NEAR(loss.item<double>(), (1.0 / 6 + 1.0 / 5) / 2, 1e-12);
    loss.backward();
    const torch::Tensor g = raw.grad();
    const double expected[2][3] = {{1.0 / 27, 2.0 / 27, -5.0 / 54}, {-8.0 / 125, 0, 6.0 / 125}};
    for (int i = 0; i < 2; ++i) {
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(g[i][k].item<double>(), expected[i][k] / 2, 1e-12) << i << "," << k;
    }
}

TEST(NetworkTest, LossIsZeroWhenAlignedAndOneWhenOpposite) {
    const torch::Tensor t = torch::tensor({{0.0, 0.6, 0.8}}, torch::kFloat64);
    EXPECT_NEAR(OrientationLoss(t * 7, t).item<double>(), 0, 1e-12);  // scale does not matter
    EXPECT_NEAR(OrientationLoss(-t, t).item<double>(), 1, 1e-12);
}

TEST(NetworkTest, ShapeAndParameterCountFollowVgg16TimesWidth) {
    const ModelConfig c = SmallConfig(Modality::kRgbd, true);
    EXPECT_EQ(BlockChannels(0.125), (std::array<int64_t, 5>{8, 16, 32, 64, 64}));
    EXPECT_EQ(HiddenWidth(0.125), 512);
    OrientationNet net(c);
    // 13 convolutions without bias (BatchNorm follows), 13 BatchNorms, 3 linear layers.
    const std::vector<std::pair<int64_t, int64_t>> convs = {
        {4, 8},   {8, 8},   {8, 16},  {16, 16}, {16, 32}, {32, 32}, {32, 32},
        {32, 64}, {64, 64}, {64, 64}, {64, 64}, {64, 64}, {64, 64}};
    int64_t expected = 0;
    for (const auto& [in, out] : convs) expected += in * out * 9 + 2 * out;
    expected += (64 * 2 * 2) * 512 + 512 + 512 * 512 + 512 + 512 * 3 + 3;
    int64_t actual = 0;
    for (const torch::Tensor& p : net->parameters()) actual += p.numel();
    EXPECT_EQ(actual, expected);  // about 0.63 M, as reference/estimator.md's table
    net->eval();
    EXPECT_EQ(net->forward(torch::zeros({5, 4, 64, 64})).sizes(), (std::vector<int64_t>{5, 3}));
}

TEST(NetworkTest, FusedInferenceEqualsBatchNormInEvalMode) {
    const ModelConfig c = SmallConfig(Modality::kRgb, true);
    OrientationModel model(c, 3);
    OrientationNet& net = model.impl().net;
    {
        // Move the running statistics away from their initial (0, 1).
        torch::NoGradGuard no_grad;
        net->train();
        for (int i = 0; i < 5; ++i) net->forward(torch::randn({16, 3, 64, 64}) * 2 + 1);
        net->eval();
    }
    const torch::Tensor x = torch::randn({8, 3, 64, 64});
    torch::Tensor reference;
    {
        torch::NoGradGuard no_grad;
        reference = NormaliseOrientation(net->forward(x));
    }
    model.impl().Invalidate();
    torch::Tensor fused;
    {
        c10::InferenceMode inference;
        fused = model.impl().Infer(x);
    }
    EXPECT_LT((fused - reference).abs().max().item<double>(), 1e-5);
}

TEST(NetworkTest, SaveLoadRoundTripGivesIdenticalPredictions) {
    const std::filesystem::path dir = testing::ScratchDir();
    ModelConfig c = SmallConfig(Modality::kRgbd, true);
    c.crop.margin = 0.2;
    c.dropout = 0.1;
    OrientationModel model(c, 11);
    {
        torch::NoGradGuard no_grad;
        model.impl().net->train();
        model.impl().net->forward(torch::randn({16, 4, 64, 64}));  // non-trivial running stats
        model.impl().net->eval();
        model.impl().Invalidate();
    }
    model.info().coverage.Add(12, -30);
    model.info().camera.fx = 600;
    model.info().dataset = "somewhere";
    model.info().best_epoch = 7;
    model.Save(dir / "m.pt");
    const OrientationModel loaded = OrientationModel::Load(dir / "m.pt");
    EXPECT_EQ(loaded.config().modality, Modality::kRgbd);
    EXPECT_EQ(loaded.config().crop.margin, 0.2);
    EXPECT_EQ(loaded.config().dropout, 0.1);
    EXPECT_EQ(loaded.info().coverage.counts, model.info().coverage.counts);
    EXPECT_EQ(loaded.info().camera.fx, 600);
    EXPECT_EQ(loaded.info().dataset, "somewhere");
    EXPECT_EQ(loaded.info().best_epoch, 7);
    const std::vector<float> crops = RandomCrops(20, c);
    const auto a = model.PredictNetworkFrame(crops.data(), 20, 8);
    const auto b = loaded.PredictNetworkFrame(crops.data(), 20, 8);
    for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i], b[i]) << i;  // bit for bit
        EXPECT_NEAR(a[i].norm(), 1, 1e-6);
    }
}

// The crops mirrored left-right, in the SampleSet layout.
std::vector<float> Mirrored(const std::vector<float>& crops, const ModelConfig& c) {
    const int64_t s = c.crop.input_size_px;
    const int64_t n = static_cast<int64_t>(crops.size()) / (ChannelCount(c.modality) * s * s);
    const torch::Tensor t =
        torch::from_blob(const_cast<float*>(crops.data()), {n, ChannelCount(c.modality), s, s})
            .flip({3})
            .contiguous();
    return std::vector<float>(t.data_ptr<float>(), t.data_ptr<float>() + t.numel());
}

TEST(NetworkTest, AMirrorModelPredictsTheMirrorForTheMirroredCrop) {
    const std::filesystem::path dir = testing::ScratchDir();
    ModelConfig c = SmallConfig(Modality::kRgbd, true);
    const std::vector<float> crops = RandomCrops(12, c), mirrored = Mirrored(crops, c);
    // Without the mirror mean a network (random weights) is not symmetric...
    const OrientationModel plain(c, 3);
    const auto p = plain.PredictNetworkFrame(crops.data(), 12, 5);
    const auto pm = plain.PredictNetworkFrame(mirrored.data(), 12, 5);
    double asymmetry = 0;
    for (size_t i = 0; i < p.size(); ++i)
        asymmetry = std::max(
            asymmetry, (p[i] - Eigen::Vector3d(-pm[i].x(), pm[i].y(), pm[i].z())).norm());
    EXPECT_GT(asymmetry, 1e-3);
    // ...with it the same weights are, and the flag survives a save.
    c.mirror = true;
    OrientationModel(c, 3).Save(dir / "mirror.pt");
    const OrientationModel model = OrientationModel::Load(dir / "mirror.pt");
    ASSERT_TRUE(model.config().mirror);
    const auto a = model.PredictNetworkFrame(crops.data(), 12, 5);
    const auto b = model.PredictNetworkFrame(mirrored.data(), 12, 5);
    for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_NEAR(a[i].x(), -b[i].x(), 1e-6) << i;
        EXPECT_NEAR(a[i].y(), b[i].y(), 1e-6) << i;
        EXPECT_NEAR(a[i].z(), b[i].z(), 1e-6) << i;
        EXPECT_NEAR(a[i].norm(), 1, 1e-6);
    }
}

TEST(NetworkTest, LoadRejectsAFileThatIsNoModel) {
    const std::filesystem::path dir = testing::ScratchDir();
    EXPECT_THROW(OrientationModel::Load(dir / "missing.pt"), Error);
    { std::ofstream(dir / "junk.pt") << "not a model"; }
    try {
        OrientationModel::Load(dir / "junk.pt");
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), Error::Kind::kBadInput);
        EXPECT_NE(std::string(e.what()).find("junk.pt: cannot read the model"), std::string::npos)
            << e.what();
    }
}

TEST(NetworkTest, BackgroundAugmentationRepaintsOnlyAroundTheFruit) {
    torch::manual_seed(1);
    const torch::Tensor x = torch::randn({4, 4, 16, 16}) * 0.3;
    torch::Tensor mask = torch::zeros({4, 1, 16, 16});
    mask.slice(2, 4, 12).slice(3, 4, 12).fill_(1);
    Augmentation a;
    a.enabled = true;
    a.brightness = a.hue = a.noise = a.jitter = 0;
    a.background = 1;
    const torch::Tensor y = AugmentBatch(x, mask, a);
    const torch::Tensor fruit = mask.expand({4, 3, 16, 16}).to(torch::kBool);
    EXPECT_LT((y.slice(1, 0, 3) - x.slice(1, 0, 3)).masked_select(fruit).abs().max().item<double>(),
              1e-5);
    EXPECT_GT(
        (y.slice(1, 0, 3) - x.slice(1, 0, 3)).masked_select(~fruit).abs().mean().item<double>(),
        0.1);
    EXPECT_TRUE(torch::equal(y.slice(1, 3), x.slice(1, 3)));  // depth is geometry: untouched
    a.background = 0;
    EXPECT_LT((AugmentBatch(x, mask, a) - x).abs().max().item<double>(),
              1e-5);  // all off: identity
}

}  // namespace
}  // namespace berrysynth::estimator
