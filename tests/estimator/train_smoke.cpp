// CI-sized run of the whole estimator path through the CLI: render a few hundred berries with
// the paper's training spec, train a few epochs, evaluate, predict. Not a *_test.cpp so that it
// builds into its own binary with the `integration` label.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "tests/test_paths.h"
#include "tests/tools/cli.h"

namespace berrysynth::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

TEST(EstimatorSmokeTest, RenderTrainEvalPredict) {
    const fs::path dir = ScratchDir();
    const fs::path data = dir / "data", model = dir / "model.pt", eval = dir / "eval";
    // 50 frames of 6 berries: about 300 crops.
    const CommandResult render =
        RunBerrysynth("render scenes/paper/train.yaml -o " + Quoted(data) + " -n 50 --seed 7 -q");
    ASSERT_EQ(render.exit_code, 0) << render.output;

    // One thread: ctest runs tests side by side, and two OpenMP threads on a busy core collapse.
    const CommandResult train =
        RunBerrysynth("train " + Quoted(data) + " -o " + Quoted(model) +
                      " --modality rgbd --epochs 4 --patience 10 --threads 1 --seed 3");
    ASSERT_EQ(train.exit_code, 0) << train.output;
    const std::regex epoch_line(
        R"(epoch +(\d+)/4 +train loss ([0-9.]+) +val loss ([0-9.]+) +val mean +([0-9.]+) deg)");
    std::vector<double> val_loss;
    for (std::sregex_iterator it(train.output.begin(), train.output.end(), epoch_line), end;
         it != end; ++it) {
        val_loss.push_back(std::stod((*it)[3]));
    }
    ASSERT_EQ(val_loss.size(), 4u) << train.output;
    EXPECT_LT(*std::min_element(val_loss.begin() + 1, val_loss.end()), val_loss.front())
        << train.output;
    ASSERT_TRUE(fs::is_regular_file(model));

    const CommandResult evaluation =
        RunBerrysynth("eval " + Quoted(model) + " " + Quoted(data) + " -o " + Quoted(eval) + " --threads 1");
    ASSERT_EQ(evaluation.exit_code, 0) << evaluation.output;
    const json metrics = ReadJson(eval / "metrics.json");
    for (const char* key :
         {"n", "mean_deg", "median_deg", "p90_deg", "acc_10deg", "acc_20deg",
          "ms_per_sample_batch1", "samples_per_s_batch64", "modality", "input_size"}) {
        EXPECT_TRUE(metrics.contains(key)) << key;
    }
    EXPECT_EQ(metrics["modality"], "rgbd");
    EXPECT_GT(metrics["n"].get<int>(), 200);
    // The parts of the test set split it whole: by training coverage, and by visibility.
    EXPECT_EQ(metrics["uncovered"]["n"].get<int>() + metrics["covered"]["n"].get<int>(), metrics["n"].get<int>());
    int by_visibility = 0;
    for (const json& bin : metrics["by_visib_fract"]) by_visibility += bin["n"].get<int>();
    EXPECT_EQ(by_visibility, metrics["n"].get<int>());
    const json predictions = ReadJson(eval / "predictions.json");
    ASSERT_EQ(predictions.size(), metrics["n"].get<size_t>());
    for (const json& p : predictions) {
        const auto v = p["stem_to_tip"].get<std::array<double, 3>>();
        EXPECT_NEAR(v[0] * v[0] + v[1] * v[1] + v[2] * v[2], 1, 1e-6);
        EXPECT_GE(p["annotation_id"].get<int64_t>(), 1);
    }
    for (const char* png : {"error_histogram.png", "error_map.png", "best_worst.png"}) {
        EXPECT_GT(fs::file_size(eval / png), 1000u) << png;
    }

    // The deployment path: the first frame's boxes as a detector would give them.
    const json annotations = ReadJson(data / "annotations.json");
    json boxes = json::array();
    for (const json& a : annotations["annotations"]) {
        if (a["image_id"] == 1)
            boxes.push_back({{"image_id", 1}, {"bbox", a["bbox"]}, {"score", 0.9}});
    }
    ASSERT_FALSE(boxes.empty());
    std::ofstream(dir / "boxes.json") << boxes.dump();
    const CommandResult predict =
        RunBerrysynth("predict --model " + Quoted(model) + " --rgb " + Quoted(data / "rgb/000000.png") + " --depth " +
                      Quoted(data / "depth/000000.png") + " --boxes " + Quoted(dir / "boxes.json") + " -o " +
                      Quoted(dir / "predicted.json"));
    ASSERT_EQ(predict.exit_code, 0) << predict.output;
    const json predicted = ReadJson(dir / "predicted.json");
    ASSERT_EQ(predicted.size(), boxes.size());
    for (const json& p : predicted) {
        const auto v = p["stem_to_tip"].get<std::array<double, 3>>();
        EXPECT_NEAR(v[0] * v[0] + v[1] * v[1] + v[2] * v[2], 1, 1e-6);
    }
}

TEST(EstimatorSmokeTest, BadInputsExitTwo) {
    const fs::path dir = ScratchDir();
    const CommandResult missing =
        RunBerrysynth("train " + Quoted(dir / "nothing") + " -o " + Quoted(dir / "m.pt"));
    EXPECT_EQ(missing.exit_code, 2) << missing.output;
    EXPECT_EQ(RunBerrysynth("train " + Quoted(dir) + " -o m.pt --input-size 70").exit_code, 1);
    EXPECT_EQ(RunBerrysynth("train " + Quoted(dir) + " -o m.pt --modality depth").exit_code, 1);
    std::ofstream(dir / "junk.pt") << "junk";
    const CommandResult junk =
        RunBerrysynth("eval " + Quoted(dir / "junk.pt") + " " + Quoted(dir) + " -o " + Quoted(dir / "e"));
    EXPECT_EQ(junk.exit_code, 2) << junk.output;
    EXPECT_NE(junk.output.find("junk.pt: cannot read the model"), std::string::npos) << junk.output;
}

}  // namespace
}  // namespace berrysynth::testing
