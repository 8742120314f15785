// The deployment path through the real CLI (issue 23): eval cuts and centres each crop as predict
// does from a box alone, reports jittered boxes and the fruit its filter dropped, and train
// survives kill -9 with --resume. Small models on a few rendered frames, a few seconds each.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "tests/test_paths.h"
#include "tests/tools/cli.h"

namespace berrysynth::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// `frames` frames of one of the paper's test specs (six berries each, ideal depth) in DIR/NAME.
fs::path Render(const fs::path& dir, int frames, const std::string& spec = "test.yaml",
                const std::string& name = "data") {
    const fs::path data = dir / name;
    const CommandResult r = RunBerrysynth("render scenes/paper/" + spec + " -o " + Quoted(data) +
                                          " -n " + std::to_string(frames) + " -q");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return data;
}

// A small, briefly trained RGB-D model: what it predicts matters less than that it is one model.
fs::path TinyModel(const fs::path& dir, const fs::path& data, const std::string& extra = "") {
    const fs::path model = dir / "m.pt";
    const CommandResult r = RunBerrysynth("train " + Quoted(data) + " -o " + Quoted(model) +
                                          " --modality rgbd --epochs 1 --width 0.0625 "
                                          "--input-size 32 --threads 1 -q " + extra);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return model;
}

TEST(EstimatorDeployTest, EvalAndPredictGiveTheSameVectorForTheSameBox) {
    const fs::path dir = ScratchDir();
    const fs::path model = TinyModel(dir, Render(dir, 3));
    // Frame 0 alone: eval then sends predict's batch (the same crops in the same order), so that
    // equal crops give bit-equal vectors; batches of other sizes differ in the last bits.
    const fs::path frame = Render(dir, 1, "test.yaml", "frame0");
    std::map<std::string, json> eval;
    for (const std::string reference : {"box", "mask"}) {
        const fs::path out = dir / ("eval_" + reference);
        const CommandResult r = RunBerrysynth("eval " + Quoted(model) + " " + Quoted(frame) + " -o " +
                                              Quoted(out) + " --threads 1 -q --depth-reference " +
                                              reference);
        ASSERT_EQ(r.exit_code, 0) << r.output;
        EXPECT_EQ(ReadJson(out / "metrics.json")["depth_reference"], reference);
        eval[reference] = ReadJson(out / "predictions.json");
    }

    // The evaluated fruit's annotation boxes, in eval's order, given to predict as a detector's.
    std::map<int64_t, json> box_of;
    const json annotations = ReadJson(frame / "annotations.json");  // outlives the loop
    for (const json& a : annotations["annotations"])
        box_of[a["id"].get<int64_t>()] = a["bbox"];
    json boxes = json::array();
    for (const json& p : eval["box"])
        boxes.push_back({{"bbox", box_of.at(p["annotation_id"].get<int64_t>())}});
    ASSERT_GE(boxes.size(), 3u);
    std::ofstream(dir / "boxes.json") << boxes.dump();
    const CommandResult predict = RunBerrysynth(
        "predict --model " + Quoted(model) + " --rgb " + Quoted(frame / "rgb/000000.png") + " --depth " +
        Quoted(frame / "depth/000000.png") + " --boxes " + Quoted(dir / "boxes.json") + " -o " +
        Quoted(dir / "predicted.json"));
    ASSERT_EQ(predict.exit_code, 0) << predict.output;
    const json predicted = ReadJson(dir / "predicted.json");
    ASSERT_EQ(predicted.size(), boxes.size());
    int differ_from_mask = 0;
    for (size_t k = 0; k < predicted.size(); ++k) {
        EXPECT_EQ(predicted[k]["stem_to_tip"], eval["box"][k]["stem_to_tip"]) << k;
        differ_from_mask += predicted[k]["stem_to_tip"] != eval["mask"][k]["stem_to_tip"];
    }
    // Centred on the ground-truth mask (eval before issue 23) the depth, so the vectors, differ
    // for most berries (for a few the two medians round to the same millimetre): the comparison
    // tells the two apart.
    EXPECT_GE(differ_from_mask, 2);
}

struct Drops {
    int fruit = 0, visibility = 0, area = 0;
};

// The model's filter applied to annotations.json by hand: fruit under `min_visib` visible are
// dropped for visibility, the remaining ones under `min_area` pixels for their area.
Drops CountDrops(const fs::path& data, double min_visib, int64_t min_area) {
    Drops d;
    const json annotations = ReadJson(data / "annotations.json");
    for (const json& a : annotations["annotations"]) {
        if (a["category_id"] != 1) continue;
        ++d.fruit;
        if (a["visib_fract"].get<double>() < min_visib) {
            ++d.visibility;
        } else if (a["area"].get<int64_t>() < min_area) {
            ++d.area;
        }
    }
    return d;
}

TEST(EstimatorDeployTest, JitteredBoxesAreDeterministicAndDropsMatchACount) {
    const fs::path dir = ScratchDir();
    // Berries among plants, so that some are hidden: the visibility filter at its default, the
    // area filter at the median area of the fruit visible enough, so that both drop some.
    const fs::path data = Render(dir, 4, "test_foliage.yaml");
    const double min_visib = 0.3;
    std::vector<int64_t> area;
    const json annotations = ReadJson(data / "annotations.json");
    for (const json& a : annotations["annotations"]) {
        if (a["category_id"] == 1 && a["visib_fract"].get<double>() >= min_visib)
            area.push_back(a["area"].get<int64_t>());
    }
    ASSERT_GE(area.size(), 8u);
    std::sort(area.begin(), area.end());
    const int64_t min_area = area[area.size() / 2];
    const Drops expected = CountDrops(data, min_visib, min_area);
    ASSERT_GE(expected.visibility, 1);
    ASSERT_GE(expected.area, 1);
    const fs::path model =
        TinyModel(dir, data, "--min-visib 0.3 --min-area " + std::to_string(min_area));

    std::vector<json> metrics;
    std::string printout;
    for (const std::string run : {"a", "b", "c"}) {
        const fs::path out = dir / ("eval_" + run);
        const CommandResult r =
            RunBerrysynth("eval " + Quoted(model) + " " + Quoted(data) + " -o " + Quoted(out) + " --threads 1" +
                          (run == "c" ? " --jitter-seed 2" : ""));
        ASSERT_EQ(r.exit_code, 0) << r.output;
        metrics.push_back(ReadJson(out / "metrics.json"));
        if (run == "a") printout = r.output;
    }
    const json& m = metrics[0];
    EXPECT_EQ(m["fruit"].get<int>(), expected.fruit);
    EXPECT_EQ(m["dropped_visib_fract"].get<int>(), expected.visibility);
    EXPECT_EQ(m["dropped_area"].get<int>(), expected.area);
    EXPECT_EQ(m["n"].get<int>(), expected.fruit - expected.visibility - expected.area);
    std::ostringstream line;
    line << "fruit " << expected.fruit << ": dropped " << expected.visibility
         << " less visible than";
    EXPECT_NE(printout.find(line.str()), std::string::npos) << printout;
    EXPECT_NE(printout.find(", " + std::to_string(expected.area) + " under " +
                            std::to_string(min_area) + " px"),
              std::string::npos)
        << printout;

    // The default levels, 5 % and 10 %, every fruit in each; the same seed the same figures.
    ASSERT_EQ(m["box_jitter"].size(), 2u) << m.dump(1);
    EXPECT_EQ(m["box_jitter"][0]["jitter"], 0.05);
    EXPECT_EQ(m["box_jitter"][1]["jitter"], 0.1);
    for (const json& level : m["box_jitter"]) {
        EXPECT_EQ(level["n"], m["n"]);
        EXPECT_EQ(level["seed"], 1);
    }
    EXPECT_EQ(metrics[1]["box_jitter"], m["box_jitter"]);
    // Jittered boxes give other crops than the exact ones, and another seed other jitter.
    EXPECT_NE(m["box_jitter"][0]["mean_deg"], m["mean_deg"]);
    EXPECT_NE(metrics[2]["box_jitter"][1]["mean_deg"], m["box_jitter"][1]["mean_deg"]);
    EXPECT_NE(printout.find("boxes jittered by 5 %: mean"), std::string::npos) << printout;
}

// Each epoch's line without its timing (samples/s, seconds): what resumed and uninterrupted
// runs must share.
std::map<int, std::string> EpochLines(const std::string& log) {
    static const std::regex line(R"(epoch +(\d+)/\d+ +(train loss .* lr \S+))");
    std::map<int, std::string> out;
    for (std::sregex_iterator it(log.begin(), log.end(), line), end; it != end; ++it)
        out[std::stoi((*it)[1])] = (*it)[2];
    return out;
}

TEST(EstimatorDeployTest, TrainResumedAfterKillNineEqualsAnUninterruptedRun) {
    const fs::path dir = ScratchDir();
    const fs::path data = Render(dir, 12);
    // About 0.3 s an epoch on one thread: time to kill it between two checkpoints.
    // --augment: the resumed run must also continue torch's random stream.
    const std::string options =
        " --modality rgbd --epochs 5 --patience 10 --threads 1 --seed 3 --augment";
    const fs::path whole = dir / "whole.pt", stopped = dir / "stopped.pt";
    const fs::path checkpoint = stopped.string() + ".checkpoint";
    const CommandResult uninterrupted =
        RunBerrysynth("train " + Quoted(data) + " -o " + Quoted(whole) + options);
    ASSERT_EQ(uninterrupted.exit_code, 0) << uninterrupted.output;
    EXPECT_FALSE(fs::exists(whole.string() + ".checkpoint"));  // removed once the model is written
    const std::map<int, std::string> whole_epochs = EpochLines(uninterrupted.output);
    ASSERT_EQ(whole_epochs.size(), 5u) << uninterrupted.output;

    // kill -9 as soon as the first checkpoint is there.
    const CommandResult killed = RunShell(
        "cd " + Quoted(SourceDir()) + " && { " + Quoted(BerrysynthBinary()) + " train " + Quoted(data) + " -o " +
        Quoted(stopped) + options + " > " + Quoted(dir / "killed.log") + " 2>&1 & pid=$!; while [ ! -e " +
        Quoted(checkpoint) + " ] && kill -0 $pid 2>/dev/null; do sleep 0.01; done; kill -9 $pid; " +
        "wait $pid; echo status $?; }");
    ASSERT_NE(killed.output.find("status 137"), std::string::npos)
        << killed.output << Slurp(dir / "killed.log");
    ASSERT_TRUE(fs::exists(checkpoint)) << Slurp(dir / "killed.log");
    ASSERT_FALSE(fs::exists(stopped)) << "the training ended before it was killed";

    // The checkpoint is not overwritten by mistake, nor continued with other options.
    const CommandResult refused = RunBerrysynth("train " + Quoted(data) + " -o " + Quoted(stopped) + options);
    EXPECT_EQ(refused.exit_code, 2) << refused.output;
    EXPECT_NE(refused.output.find("--resume continues it"), std::string::npos) << refused.output;
    const CommandResult other =
        RunBerrysynth("train " + Quoted(data) + " -o " + Quoted(stopped) + options + " --resume --lr 0.002");
    EXPECT_EQ(other.exit_code, 2) << other.output;
    EXPECT_NE(other.output.find("the checkpoint was made with lr 0.001"), std::string::npos)
        << other.output;

    const CommandResult resumed =
        RunBerrysynth("train " + Quoted(data) + " -o " + Quoted(stopped) + options + " --resume");
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
    std::smatch after;
    ASSERT_TRUE(std::regex_search(resumed.output, after, std::regex(R"(resumed after epoch (\d))")))
        << resumed.output;
    const int from = std::stoi(after[1]);
    EXPECT_GE(from, 1);
    EXPECT_LT(from, 5);
    EXPECT_FALSE(fs::exists(checkpoint));
    // The resumed epochs are the uninterrupted run's, to the printed digit ...
    const std::map<int, std::string> resumed_epochs = EpochLines(resumed.output);
    ASSERT_EQ(resumed_epochs.size(), static_cast<size_t>(5 - from)) << resumed.output;
    for (const auto& [epoch, text] : resumed_epochs)
        EXPECT_EQ(text, whole_epochs.at(epoch)) << epoch;
    // ... and so is the model, bit for bit (one torch thread): predict prints the same vectors.
    std::string vectors[2];
    for (int k = 0; k < 2; ++k) {
        const CommandResult p = RunBerrysynth(
            "predict --model " + Quoted(k == 0 ? whole : stopped) + " --rgb " + Quoted(data / "rgb/000000.png") +
            " --depth " + Quoted(data / "depth/000000.png") + " --boxes " +
            Quoted(data / "annotations.json"));
        ASSERT_EQ(p.exit_code, 0) << p.output;
        vectors[k] = p.output;
    }
    EXPECT_EQ(vectors[0], vectors[1]);
}

// train's --depth-reference and --crop-jitter reach the training: with one torch thread the same
// options give the same model bit for bit, so a model trained with either changed predicts
// other vectors for the same boxes.
TEST(EstimatorDeployTest, TrainDepthReferenceAndCropJitterChangeTheModel) {
    const fs::path dir = ScratchDir();
    const fs::path data = Render(dir, 3);
    const auto vectors = [&](const std::string& name, const std::string& options) {
        const CommandResult p = RunBerrysynth(
            "predict --model " + Quoted(TinyModel(dir / name, data, options)) + " --rgb " +
            Quoted(data / "rgb/000000.png") + " --depth " + Quoted(data / "depth/000000.png") +
            " --boxes " + Quoted(data / "annotations.json"));
        EXPECT_EQ(p.exit_code, 0) << p.output;
        return p.output;
    };
    const std::string mask = vectors("mask", "--depth-reference mask");
    EXPECT_EQ(vectors("default", ""), mask) << "mask is the default";
    EXPECT_NE(vectors("box", "--depth-reference box"), mask);
    EXPECT_NE(vectors("jitter", "--augment --crop-jitter 0.2"), vectors("augment", "--augment"));
}

// train --init begins from a model's weights and takes its network: started from the shipped RGB
// model and barely moved (lr 1e-9), the first epoch validates as the shipped model does on the
// paper's berries; the same run from fresh weights does not. Network options that contradict
// the model are refused.
TEST(EstimatorDeployTest, TrainInitBeginsFromTheGivenModel) {
    const fs::path dir = ScratchDir();
    const fs::path data = Render(dir, 4);
    const fs::path shipped = SourceDir() / "assets/models/rgb.pt";
    const auto first_val_mean = [&](const std::string& options) {
        const CommandResult r = RunBerrysynth("train " + Quoted(data) + " -o " +
                                              Quoted(dir / "m.pt") +
                                              " --epochs 1 --lr 1e-9 --threads 1 " + options);
        EXPECT_EQ(r.exit_code, 0) << r.output;
        std::smatch m;
        EXPECT_TRUE(std::regex_search(r.output, m, std::regex(R"(val mean +([0-9.]+) deg)")))
            << r.output;
        return m.empty() ? 0.0 : std::stod(m[1]);
    };
    const double init = first_val_mean("--init " + Quoted(shipped));  // rgb: the model's modality
    const double fresh = first_val_mean("--modality rgb");
    EXPECT_LT(init, 30);
    EXPECT_GT(fresh, init + 15);
    for (const std::string option : {"--modality rgbd", "--width 0.25"}) {
        const CommandResult r = RunBerrysynth("train " + Quoted(data) + " -o " +
                                              Quoted(dir / "refused.pt") + " --init " +
                                              Quoted(shipped) + " " + option);
        EXPECT_EQ(r.exit_code, 2) << r.output;
        EXPECT_NE(r.output.find("the model to start from has " + option.substr(0, option.find(' '))),
                  std::string::npos)
            << r.output;
        EXPECT_FALSE(fs::exists(dir / "refused.pt"));
    }
}

// train takes several datasets as one set: their frames and crops add up.
TEST(EstimatorDeployTest, TrainOnSeveralDatasetsTakesTheCropsOfAll) {
    const fs::path dir = ScratchDir();
    const fs::path a = Render(dir, 2, "test.yaml", "a"), b = Render(dir, 3, "train.yaml", "b");
    const auto counts = [&](const std::string& datasets) {
        const CommandResult r = RunBerrysynth("train " + datasets + " -o " + Quoted(dir / "m.pt") +
                                              " --epochs 1 --width 0.0625 --input-size 32 "
                                              "--threads 1 --force");
        EXPECT_EQ(r.exit_code, 0) << r.output;
        std::smatch m;
        EXPECT_TRUE(std::regex_search(
            r.output, m, std::regex(R"(([0-9]+) frames, [0-9]+ fruit, ([0-9]+) crops)")))
            << r.output;
        return m.empty() ? std::pair<int, int>() : std::pair(std::stoi(m[1]), std::stoi(m[2]));
    };
    const auto one = counts(Quoted(a)), other = counts(Quoted(b));
    const auto both = counts(Quoted(a) + " " + Quoted(b));
    EXPECT_EQ(one.first, 2);
    EXPECT_EQ(both.first, 5);
    EXPECT_GT(one.second, 0);
    EXPECT_EQ(both.second, one.second + other.second);
}

// predict without --model takes the shipped model for its inputs (assets/models/rgbd.pt with
// depth, rgb.pt without), and both are trained models: on a frame of the paper's test their
// vectors are near the labels (the shipped models' mean on the whole paper test is 9-12 deg).
TEST(EstimatorDeployTest, PredictWithoutModelUsesTheShippedOnes) {
    const fs::path dir = ScratchDir();
    const fs::path data = Render(dir, 1);
    const std::string images = " --rgb " + Quoted(data / "rgb/000000.png") + " --boxes " +
                               Quoted(data / "annotations.json") + " -o ";
    const std::string depth = " --depth " + Quoted(data / "depth/000000.png");
    const fs::path models = SourceDir() / "assets/models";
    const json labels = ReadJson(data / "annotations.json")["annotations"];
    for (const std::string modality : {"rgbd", "rgb"}) {
        const std::string inputs = modality == "rgbd" ? depth : "";
        const fs::path shipped = dir / (modality + "_shipped.json"), given = dir / (modality + ".json");
        const CommandResult a = RunBerrysynth("predict" + inputs + images + Quoted(shipped));
        ASSERT_EQ(a.exit_code, 0) << a.output;
        const CommandResult b = RunBerrysynth("predict --model " + Quoted(models / (modality + ".pt")) +
                                              inputs + images + Quoted(given));
        ASSERT_EQ(b.exit_code, 0) << b.output;
        const json predicted = ReadJson(shipped);
        EXPECT_EQ(predicted, ReadJson(given)) << modality;
        ASSERT_EQ(predicted.size(), labels.size());
        double sum_deg = 0;
        for (size_t k = 0; k < labels.size(); ++k) {
            double dot = 0;
            for (int i = 0; i < 3; ++i)
                dot += predicted[k]["stem_to_tip"][i].get<double>() * labels[k]["stem_to_tip"][i].get<double>();
            sum_deg += std::acos(std::clamp(dot, -1.0, 1.0)) * 180 / 3.141592653589793;
        }
        EXPECT_LT(sum_deg / labels.size(), 30) << modality;
    }
}

}  // namespace
}  // namespace berrysynth::testing
