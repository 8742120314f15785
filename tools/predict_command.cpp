// berrysynth predict [--model MODEL.pt] --rgb IMG [--depth IMG] --boxes BOXES.json: stem-to-tip per box.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <opencv2/imgcodecs.hpp>

#include "estimator/box_predictor.h"
#include "estimator/crop.h"
#include "estimator/orientation_model.h"
#include "scene/error.h"
#include "tools/commands.h"

namespace berrysynth::tools {

Command AddPredictCommand(CLI::App& app) {
    struct Args {
        std::string model, rgb, depth, boxes, out;
        double depth_unit_m = 0.001;
        std::vector<double> intrinsics;
        int threads = 1;
    };
    auto args = std::make_shared<Args>();
    CLI::App* sub =
        app.add_subcommand(kEstimatorCommands[2].first, kEstimatorCommands[2].second);
    sub->add_option("-m,--model", args->model,
                    "Model file from berrysynth train (default: the shipped model for the inputs, "
                    "assets/models/rgbd.pt with --depth, rgb.pt without)");
    sub->add_option("--rgb", args->rgb, "Colour image (8-bit, as the camera gives it)")->required();
    sub->add_option("--depth", args->depth,
                    "Depth image aligned to the colour image (16-bit, 0 = invalid)");
    sub->add_option("--depth-unit", args->depth_unit_m, "Metres per depth unit")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    sub->add_option("--boxes", args->boxes,
                    "Detections: COCO results list [{\"bbox\": [x, y, w, h], ...}]")
        ->required();
    sub->add_option("--intrinsics", args->intrinsics,
                    "fx fy cx cy of the colour camera (default: the training set's)")
        ->expected(4);
    sub->add_option("-o,--out", args->out, "Write the predictions here instead of printing them");
    sub->add_option("--threads", args->threads, "Torch threads")
        ->check(CLI::Range(1, 64))
        ->capture_default_str();
    return {
        sub, [args] {
            estimator::ConfigureRuntime(args->threads);
            if (args->model.empty()) {
                args->model = (std::filesystem::path(BERRYSYNTH_MODEL_DIR) /
                               (args->depth.empty() ? "rgb.pt" : "rgbd.pt"))
                                  .string();
                if (!std::filesystem::exists(args->model)) {
                    ThrowBadInput(args->model +
                                  ": no --model given and no shipped model here; train one "
                                  "(README, \"Orientation estimator\") and pass it with --model");
                }
            }
            const estimator::OrientationModel model =
                estimator::OrientationModel::Load(args->model);
            const bool rgbd = model.config().modality == estimator::Modality::kRgbd;
            if (rgbd && args->depth.empty()) {
                throw CLI::ValidationError(
                    "--depth", "this model was trained on RGB-D and needs the depth image");
            }
            const cv::Mat bgr = cv::imread(args->rgb, cv::IMREAD_COLOR);
            if (bgr.empty()) ThrowBadInput(args->rgb + ": cannot read the colour image");
            cv::Mat depth_m;
            if (rgbd) {
                const cv::Mat raw = cv::imread(args->depth, cv::IMREAD_UNCHANGED);
                if (raw.empty()) ThrowBadInput(args->depth + ": cannot read the depth image");
                if (raw.type() != CV_16UC1)
                    ThrowBadInput(args->depth + ": the depth image must be 16-bit, one channel");
                if (raw.size() != bgr.size())
                    ThrowBadInput(args->depth +
                                  ": the depth image's size differs from the colour image's");
                depth_m = estimator::DepthToMetres(raw, args->depth_unit_m);
            }
            scene::CameraIntrinsics camera = model.info().camera;
            if (!args->intrinsics.empty()) {
                camera = scene::CameraIntrinsics{};
                camera.name = "command line";
                camera.width = bgr.cols, camera.height = bgr.rows;
                camera.fx = args->intrinsics[0], camera.fy = args->intrinsics[1];
                camera.cx = args->intrinsics[2], camera.cy = args->intrinsics[3];
            } else if (model.config().ray_frame &&
                       (camera.width != bgr.cols || camera.height != bgr.rows)) {
                ThrowBadInput(args->rgb + ": the image is " + std::to_string(bgr.cols) + "x" +
                              std::to_string(bgr.rows) + " but the model's training camera was " +
                              std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                              "; pass --intrinsics fx fy cx cy");
            }
            const std::vector<estimator::Detection> detections =
                estimator::ReadDetectionsJson(args->boxes);
            const std::string json = estimator::BoxPredictionsToJson(
                estimator::PredictBoxes(model, bgr, depth_m, detections, camera));
            if (args->out.empty()) {
                std::fputs(json.c_str(), stdout);
            } else {
                std::ofstream out(args->out, std::ios::binary);
                out << json;
                if (!out.good()) ThrowIo(args->out + ": cannot write the predictions");
            }
            return 0;
        }};
}

}  // namespace berrysynth::tools
