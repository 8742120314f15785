#include "estimator/box_predictor.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "estimator/angle_metrics.h"
#include "estimator/crop.h"
#include "estimator/sample_set.h"
#include "scene/error.h"
#include "scene/orientation.h"

namespace berrysynth::estimator {
namespace {

using nlohmann::json;

}  // namespace

std::vector<Detection> ReadDetectionsJson(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) ThrowBadInput(path.string() + ": cannot read the boxes file (does it exist?)");
    std::stringstream text;
    text << in.rdbuf();
    json root;
    try {
        root = json::parse(text.str());
    } catch (const json::parse_error& e) {
        ThrowBadInput(path.string() + ": not JSON: " + e.what());
    }
    const json* list = &root;
    if (root.is_object()) {
        if (!root.contains("annotations")) {
            ThrowBadInput(path.string() +
                          ": expected a list of detections or a COCO object with \"annotations\"");
        }
        list = &root["annotations"];
    }
    if (!list->is_array()) ThrowBadInput(path.string() + ": the detections must be a JSON list");
    std::vector<Detection> out;
    for (size_t i = 0; i < list->size(); ++i) {
        const json& d = (*list)[i];
        const std::string where = path.string() + ": detection " + std::to_string(i) + ": ";
        if (!d.is_object() || !d.contains("bbox") || !d["bbox"].is_array() ||
            d["bbox"].size() != 4) {
            ThrowBadInput(where + "needs \"bbox\": [x, y, w, h]");
        }
        Detection det;
        for (int k = 0; k < 4; ++k) {
            if (!d["bbox"][k].is_number()) ThrowBadInput(where + "bbox values must be numbers");
            det.bbox[k] = d["bbox"][k].get<double>();
        }
        if (!(det.bbox[2] > 0 && det.bbox[3] > 0) || !std::isfinite(det.bbox[0]) ||
            !std::isfinite(det.bbox[1])) {
            ThrowBadInput(where + "bbox width and height must be positive");
        }
        if (d.contains("id") && d["id"].is_number_integer()) det.id = d["id"].get<int64_t>();
        if (d.contains("image_id") && d["image_id"].is_number_integer())
            det.image_id = d["image_id"].get<int64_t>();
        if (d.contains("category_id") && d["category_id"].is_number_integer())
            det.category_id = d["category_id"].get<int>();
        if (d.contains("score") && d["score"].is_number()) det.score = d["score"].get<double>();
        out.push_back(det);
    }
    return out;
}

std::vector<BoxPrediction> PredictBoxes(const OrientationModel& model, const cv::Mat& bgr8,
                                        const cv::Mat& depth_m,
                                        const std::vector<Detection>& detections,
                                        const scene::CameraIntrinsics& camera) {
    const ModelConfig& config = model.config();
    SampleSet set;
    set.config = config;
    set.pixels.resize(detections.size() * set.FloatsPerSample());
    std::vector<BoxPrediction> out;
    for (size_t i = 0; i < detections.size(); ++i) {
        const Detection& d = detections[i];
        if (d.bbox[0] + d.bbox[2] < 0 || d.bbox[1] + d.bbox[3] < 0 || d.bbox[0] >= bgr8.cols ||
            d.bbox[1] >= bgr8.rows) {
            ThrowBadInput("detection " + std::to_string(i) + ": its box lies outside the " +
                          std::to_string(bgr8.cols) + "x" + std::to_string(bgr8.rows) + " image");
        }
        BoxPrediction p;
        p.detection = d;
        Sample s;
        p.depth_reference = CropBox(bgr8, depth_m, nullptr, 0, d.bbox, camera, config, s,
                                    set.pixels.data() + i * set.FloatsPerSample())
                                .depth_reference;
        set.samples.push_back(s);
        out.push_back(p);
    }
    const std::vector<Eigen::Vector3d> predicted = model.Predict(set);
    for (size_t i = 0; i < out.size(); ++i) {
        out[i].stem_to_tip = predicted[i];
        out[i].azimuth_deg = scene::AzimuthDeg(predicted[i]);
        out[i].elevation_deg = scene::ElevationDeg(predicted[i]);
    }
    return out;
}

std::string BoxPredictionsToJson(const std::vector<BoxPrediction>& predictions) {
    json out = json::array();
    for (const BoxPrediction& p : predictions) {
        json j = {{"bbox", p.detection.bbox},
                  {"score", p.detection.score},
                  {"category_id", p.detection.category_id},
                  {"stem_to_tip", {p.stem_to_tip.x(), p.stem_to_tip.y(), p.stem_to_tip.z()}},
                  {"azimuth_deg", p.azimuth_deg},
                  {"elevation_deg", p.elevation_deg}};
        if (p.detection.id != 0) j["id"] = p.detection.id;
        if (p.detection.image_id != 0) j["image_id"] = p.detection.image_id;
        out.push_back(j);
    }
    return out.dump(1) + "\n";
}

}  // namespace berrysynth::estimator
