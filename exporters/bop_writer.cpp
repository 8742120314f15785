#include "exporters/bop_writer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "exporters/dataset_writer.h"
#include "exporters/png_encoder.h"
#include "scene/error.h"
#include "scene/mesh_writer.h"

namespace berrysynth::exporters {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
namespace {

// Per-frame records and staged models of the run, under the dataset's journal.
fs::path JournalDir(const fs::path& dir) { return dir / ".berrysynth" / "bop"; }

std::string Pad6(int64_t n) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%06lld", static_cast<long long>(n));
    return buf;
}

// BOP toolkit boxes (misc.calc_2d_bbox): [xmin, ymin, xmax - xmin, ymax - ymin], no +1.
Json BopBox(const cv::Rect& r) { return Json::array({r.x, r.y, r.width - 1, r.height - 1}); }

Json Array(const double* v, int n, double scale = 1.0) {
    Json out = Json::array();
    for (int i = 0; i < n; ++i) out.push_back(v[i] * scale);
    return out;
}

// bop_toolkit's save_json layout: one top-level key per line, each value on its line.
std::string BopJson(const Json& object) {
    std::string out = "{";
    for (auto it = object.begin(); it != object.end(); ++it) {
        out += (it == object.begin() ? "\n  " : ",\n  ") + Json(it.key()).dump() + ": " + it.value().dump();
    }
    return out + "\n}\n";
}

void WritePng(const cv::Mat& image, const fs::path& path) { WriteFileAtomically(path, EncodePng(image)); }

// The BOP file is the COCO file: a hard link costs no space; copy where links are refused
// (another file system, or one without links).
void LinkOrCopy(const fs::path& from, const fs::path& to) {
    const fs::path tmp = to.string() + ".tmp";
    std::error_code ec;
    fs::remove(tmp, ec);
    fs::create_hard_link(from, tmp, ec);
    if (ec) {
        ec.clear();
        fs::copy_file(from, tmp, fs::copy_options::overwrite_existing, ec);
    }
    if (!ec) fs::rename(tmp, to, ec);
    if (ec) {
        std::error_code ignored;
        fs::remove(tmp, ignored);
        ThrowIo("cannot write " + to.string() + ": " + ec.message());
    }
}

// BOP's diameter: the largest distance between two vertices. Visiting vertices from the
// centroid outwards stops as soon as no remaining pair can beat the best one (exact, and fast
// on blob-shaped fruit where an all-pairs pass would cost seconds per model).
double Diameter(const std::vector<Eigen::Vector3d>& points) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : points) centroid += p;
    centroid /= static_cast<double>(points.size());
    std::vector<std::pair<double, size_t>> by_radius;
    for (size_t i = 0; i < points.size(); ++i) by_radius.emplace_back((points[i] - centroid).norm(), i);
    std::sort(by_radius.rbegin(), by_radius.rend());
    double best = 0;
    for (size_t i = 0; i < by_radius.size() && by_radius[i].first + by_radius[0].first > best; ++i) {
        for (size_t j = i + 1; j < by_radius.size() && by_radius[i].first + by_radius[j].first > best; ++j) {
            best = std::max(best, (points[by_radius[i].second] - points[by_radius[j].second]).norm());
        }
    }
    return best;
}

// models_info.json's entry of a fruit model, millimetres (bop_toolkit calc_model_info.py).
Json ModelInfo(const scene::Asset& asset) {
    std::vector<Eigen::Vector3d> mm;
    for (const Eigen::Vector3f& p : asset.mesh.positions) mm.push_back(p.cast<double>() * 1000.0);
    Eigen::Vector3d lo = mm[0], hi = mm[0];
    for (const Eigen::Vector3d& p : mm) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const Eigen::Vector3d stem_mm = asset.axis->stem.cast<double>() * 1000.0;
    Json info;
    info["diameter"] = Diameter(mm);
    info["min_x"] = lo.x(), info["min_y"] = lo.y(), info["min_z"] = lo.z();
    info["size_x"] = hi.x() - lo.x(), info["size_y"] = hi.y() - lo.y(), info["size_z"] = hi.z() - lo.z();
    // The model's +Z is stem-to-tip: the spin about that axis is the symmetry, and the stem is
    // a point on it.
    info["symmetries_continuous"] = Json::array({{{"axis", {0, 0, 1}}, {"offset", {stem_mm.x(), stem_mm.y(), stem_mm.z()}}}});
    info["asset"] = asset.name;
    return info;
}

// Everything that tells two fruit meshes apart, so that one mesh file loaded at two scales
// becomes two models although both carry the same `asset` name.
std::string ModelKey(const scene::Asset& asset) {
    const scene::Bounds b = scene::ComputeBounds(asset.mesh);
    char buf[512];
    std::snprintf(buf, sizeof buf, "|%zu|%zu|%.9g,%.9g,%.9g|%.9g,%.9g,%.9g|%.9g,%.9g,%.9g", asset.mesh.positions.size(),
                  asset.mesh.triangles.size(), b.min.x(), b.min.y(), b.min.z(), b.max.x(), b.max.y(), b.max.z(),
                  asset.axis->stem.x(), asset.axis->stem.y(), asset.axis->stem.z());
    return Sha256Hex(asset.name + buf).substr(0, 24);
}

}  // namespace

BopImageId BopImageOf(int64_t frame_index) {
    BERRYSYNTH_CHECK(frame_index >= 0);
    return {frame_index / kBopFramesPerScene, frame_index % kBopFramesPerScene};
}

fs::path BopSceneDir(int64_t scene_id) { return fs::path("bop") / "train_pbr" / Pad6(scene_id); }

void CheckBopCamera(const scene::CameraIntrinsics& camera) {
    const bool distorted = camera.distortion != scene::DistortionModel::kNone &&
                           std::any_of(camera.coeffs.begin(), camera.coeffs.end(), [](double c) { return c != 0; });
    if (distorted) {
        ThrowBadInput("--format bop: camera '" + camera.name + "' has " + scene::DistortionModelName(camera.distortion) +
                      " distortion, which BOP's pinhole cam_K cannot describe; set the distortion coefficients to zero or drop bop from --format");
    }
}

BopWriter::BopWriter(fs::path dataset_dir, bool resume) : dir_(std::move(dataset_dir)) {
    std::error_code ec;
    for (const fs::path& sub : {JournalDir(dir_) / "frames", JournalDir(dir_) / "models", dir_ / "bop" / "models"}) {
        fs::create_directories(sub, ec);
        if (ec) ThrowIo("cannot create " + sub.string() + ": " + ec.message());
    }
    if (!resume) return;
    // A kill mid-write leaves *.tmp files; a model without its info file is staged again.
    for (const fs::path& root : {JournalDir(dir_), dir_ / "bop"}) {
        for (const auto& entry : fs::recursive_directory_iterator(root, ec)) {
            if (entry.path().extension() == ".tmp") fs::remove(entry.path(), ec);
        }
    }
    for (const auto& entry : fs::directory_iterator(JournalDir(dir_) / "models", ec)) {
        if (entry.path().extension() == ".json") staged_.insert(entry.path().stem().string());
    }
}

std::string BopWriter::StageModel(const scene::Asset& asset) {
    const std::string key = ModelKey(asset);
    std::lock_guard lock(mutex_);
    if (staged_.count(key)) return key;
    const fs::path stem = JournalDir(dir_) / "models" / key;
    scene::WritePly(asset.mesh, stem.string() + ".ply", 1000.0);
    // The info file is the model's commit point (see the constructor).
    WriteFileAtomically(stem.string() + ".json", ModelInfo(asset).dump(1));
    staged_.insert(key);
    return key;
}

void BopWriter::WriteFrame(const scene::FrameDescription& frame, const renderer::RenderedFrame& rendered,
                           const FrameRecord& record, const cv::Mat& depth_units) {
    const ImageRecord& im = record.image;
    // BOP has one pixel grid per image: rgb, depth and masks.
    if (depth_units.size() != rendered.instance_ids.size()) {
        ThrowBadInput("--format bop needs the depth on the colour image's pixel grid (sensor.depth_alignment: aligned_to_color); drop bop from --format for raw depth streams");
    }
    const BopImageId id = BopImageOf(im.frame_index);
    const fs::path scene = dir_ / BopSceneDir(id.scene_id);
    std::error_code ec;
    for (const char* sub : {"rgb", "depth", "mask", "mask_visib"}) {
        fs::create_directories(scene / sub, ec);
        if (ec) ThrowIo("cannot create " + (scene / sub).string() + ": " + ec.message());
    }
    const std::string stem = Pad6(id.im_id);
    const std::string rgb = "rgb/" + stem + fs::path(im.file_name).extension().string();
    LinkOrCopy(dir_ / im.file_name, scene / rgb);
    LinkOrCopy(dir_ / im.depth_file_name, scene / "depth" / (stem + ".png"));

    const Eigen::Isometry3d camera_from_world = frame.world_from_camera.inverse();
    const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> r_w2c = camera_from_world.linear();
    const Eigen::Vector3d t_w2c = camera_from_world.translation();
    const double k[9] = {im.camera.fx, 0, im.camera.cx, 0, im.camera.fy, im.camera.cy, 0, 0, 1};
    Json out;
    out["camera"] = {{"cam_K", Array(k, 9)},
                     {"depth_scale", im.depth_unit_m * 1000.0},
                     {"cam_R_w2c", Array(r_w2c.data(), 9)},
                     {"cam_t_w2c", Array(t_w2c.data(), 3, 1000.0)}};
    out["width"] = im.width;
    out["height"] = im.height;
    out["rgb"] = rgb;
    out["gt"] = Json::array();
    // BOP objects are the fruit with a COCO label, in the same order: gt_id k is the frame's
    // k-th fruit annotation.
    for (const AnnotationRecord& a : record.annotations) {
        if (!a.fruit) continue;
        const auto inst = std::find_if(frame.instances.begin(), frame.instances.end(),
                                       [&](const scene::Instance& i) { return i.instance_id == a.instance_id; });
        const auto sil = std::find_if(rendered.silhouettes.begin(), rendered.silhouettes.end(),
                                      [&](const renderer::Silhouette& s) { return s.instance_id == a.instance_id; });
        BERRYSYNTH_CHECK(inst != frame.instances.end() && sil != rendered.silhouettes.end());
        const cv::Mat visib = rendered.instance_ids == a.instance_id;  // 0 / 255
        // The amodal mask holds the visible one even where the cast of the fruit alone and of
        // the whole scene round an edge pixel differently (as bbox_amodal does).
        cv::Mat all = visib.clone();
        if (sil->pixel_count > 0) all(sil->bbox).setTo(255, sil->mask);
        const std::string mask_name = stem + "_" + Pad6(static_cast<int64_t>(out["gt"].size())) + ".png";
        WritePng(visib, scene / "mask_visib" / mask_name);
        WritePng(all, scene / "mask" / mask_name);

        const int64_t px_all = cv::countNonZero(all);
        BERRYSYNTH_CHECK(px_all == a.area_amodal);  // the COCO annotation's amodal mask
        const int64_t px_valid = cv::countNonZero(all & (depth_units > 0));
        const cv::Rect box_visib(a.bbox[0], a.bbox[1], a.bbox[2], a.bbox[3]);
        const FruitLabel& f = *a.fruit;
        Json gt;
        gt["model"] = StageModel(*inst->asset);
        gt["cam_R_m2c"] = f.cam_R_m2c;
        gt["cam_t_m2c"] = f.cam_t_m2c;
        // The box from the pixel list: OpenCV 4.6's boundingRect of a mask is wrong for narrow
        // masks (a 3-column mask gave width 1; the RLE fuzzer found it).
        std::vector<cv::Point> all_pixels;
        cv::findNonZero(all, all_pixels);
        gt["info"] = {{"bbox_obj", BopBox(cv::boundingRect(all_pixels))},
                      {"bbox_visib", BopBox(box_visib)},
                      {"px_count_all", px_all},
                      {"px_count_valid", px_valid},
                      {"px_count_visib", a.area},
                      {"visib_fract", a.visib_fract}};
        gt["coco"] = {{"id", a.id},
                      {"area", a.area},
                      {"bbox", Json(a.bbox)},
                      {"segmentation", {{"size", {a.segmentation.height, a.segmentation.width}},
                                        {"counts", ToCompressedString(a.segmentation.counts)}}}};
        out["gt"].push_back(std::move(gt));
    }
    WriteFileAtomically(JournalDir(dir_) / "frames" / (FrameStem(im.frame_index) + ".json"), out.dump());
}

void BopWriter::Finish(int64_t first_frame, int64_t frame_count) {
    std::map<std::string, int> obj_ids;  // model key -> obj id, in order of first appearance
    std::vector<std::string> models;
    std::map<int64_t, std::vector<std::pair<int64_t, Json>>> scenes;  // scene id -> (im_id, record)
    for (int64_t i = first_frame; i < first_frame + frame_count; ++i) {
        const fs::path path = JournalDir(dir_) / "frames" / (FrameStem(i) + ".json");
        Json record = Json::parse(ReadFile(path), nullptr, false);
        if (record.is_discarded()) ThrowIo(path.string() + ": is not JSON; delete it and run again with --resume");
        for (const Json& gt : record["gt"]) {
            if (obj_ids.emplace(gt["model"].get<std::string>(), static_cast<int>(models.size()) + 1).second) {
                models.push_back(gt["model"]);
            }
        }
        scenes[BopImageOf(i).scene_id].emplace_back(BopImageOf(i).im_id, std::move(record));
    }
    Json categories = Json::array();
    Json models_info = Json::object();
    for (size_t m = 0; m < models.size(); ++m) {
        const std::string obj = std::to_string(m + 1);
        const fs::path staged = JournalDir(dir_) / "models" / models[m];
        LinkOrCopy(staged.string() + ".ply", dir_ / "bop" / "models" / ("obj_" + Pad6(static_cast<int64_t>(m) + 1) + ".ply"));
        models_info[obj] = Json::parse(ReadFile(staged.string() + ".json"));
        categories.push_back({{"id", m + 1}, {"name", obj}, {"supercategory", "strawberry"}});
    }
    WriteFileAtomically(dir_ / "bop" / "models" / "models_info.json", BopJson(models_info));

    for (const auto& [scene_id, frames] : scenes) {
        Json scene_camera = Json::object(), scene_gt = Json::object(), scene_gt_info = Json::object();
        Json coco = {{"info", {{"description", "berrysynth BOP export, scene " + Pad6(scene_id)}}},
                     {"licenses", Json::array()},
                     {"categories", categories},
                     {"images", Json::array()},
                     {"annotations", Json::array()}};
        for (const auto& [im_id, record] : frames) {
            const std::string key = std::to_string(im_id);
            scene_camera[key] = record["camera"];
            scene_gt[key] = Json::array();
            scene_gt_info[key] = Json::array();
            coco["images"].push_back({{"id", im_id}, {"file_name", record["rgb"]}, {"width", record["width"]}, {"height", record["height"]}});
            for (const Json& gt : record["gt"]) {
                const int obj_id = obj_ids.at(gt["model"].get<std::string>());
                scene_gt[key].push_back({{"obj_id", obj_id}, {"cam_R_m2c", gt["cam_R_m2c"]}, {"cam_t_m2c", gt["cam_t_m2c"]}});
                scene_gt_info[key].push_back(gt["info"]);
                Json a = gt["coco"];
                a["image_id"] = im_id;
                a["category_id"] = obj_id;
                a["iscrowd"] = 0;
                a["width"] = record["width"];
                a["height"] = record["height"];
                // bop_toolkit's calc_gt_coco.py flags barely visible objects the same way.
                a["ignore"] = gt["info"]["visib_fract"].get<double>() < 0.1;
                coco["annotations"].push_back(std::move(a));
            }
        }
        const fs::path dir = dir_ / BopSceneDir(scene_id);
        WriteFileAtomically(dir / "scene_camera.json", BopJson(scene_camera));
        WriteFileAtomically(dir / "scene_gt.json", BopJson(scene_gt));
        WriteFileAtomically(dir / "scene_gt_info.json", BopJson(scene_gt_info));
        WriteFileAtomically(dir / "scene_gt_coco.json", coco.dump());
    }
    if (!scenes.empty()) {
        const Json& first = scenes.begin()->second.front().second;
        const Json& k = first["camera"]["cam_K"];
        WriteFileAtomically(dir_ / "bop" / "camera.json",
                            Json{{"cx", k[2]}, {"cy", k[5]}, {"depth_scale", first["camera"]["depth_scale"]}, {"fx", k[0]},
                                 {"fy", k[4]}, {"height", first["height"]}, {"width", first["width"]}}
                                .dump(1) + "\n");
    }
}

}  // namespace berrysynth::exporters
