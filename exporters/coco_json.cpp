#include "exporters/coco_json.h"

#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "exporters/dataset_writer.h"
#include "scene/error.h"
#include "scene/frame.h"

namespace berrysynth::exporters {
namespace {

using Json = nlohmann::ordered_json;

template <size_t N>
Json Array(const std::array<double, N>& a) {
    return Json(std::vector<double>(a.begin(), a.end()));
}

// Reading with messages that name the record and the key.
class In {
public:
    In(const Json& j, std::string where) : j_(j), where_(std::move(where)) {}

    const Json& At(const char* key) const {
        if (!j_.is_object()) Fail(where_ + " must be a JSON object");
        auto it = j_.find(key);
        if (it == j_.end()) Fail(where_ + ": missing key '" + key + "'");
        return *it;
    }
    bool Has(const char* key) const { return j_.is_object() && j_.contains(key); }
    In Sub(const char* key) const { return In(At(key), where_ + "." + key); }

    template <typename T>
    T Get(const char* key) const {
        const Json& v = At(key);
        try {
            if constexpr (std::is_integral_v<T>) {
                if (!v.is_number_integer()) Fail(where_ + "." + key + " must be an integer");
            } else if constexpr (std::is_floating_point_v<T>) {
                if (!v.is_number()) Fail(where_ + "." + key + " must be a number");
            } else if constexpr (std::is_same_v<T, std::string>) {
                if (!v.is_string()) Fail(where_ + "." + key + " must be a string");
            }
            return v.get<T>();
        } catch (const nlohmann::json::exception&) {
            Fail(where_ + "." + key + " has the wrong type");
        }
    }

    template <size_t N, typename T = double>
    std::array<T, N> Fixed(const char* key) const {
        const Json& v = At(key);
        if (!v.is_array() || v.size() != N) Fail(where_ + "." + key + " must be a list of " + std::to_string(N) + " numbers");
        std::array<T, N> out{};
        for (size_t i = 0; i < N; ++i) {
            if (!v[i].is_number()) Fail(where_ + "." + key + " must be a list of numbers");
            if constexpr (std::is_integral_v<T>) {
                // Converting 1e44 to int is undefined behaviour (found by tools/fuzz).
                if (!v[i].is_number_integer() || v[i].get<double>() < std::numeric_limits<T>::min() ||
                    v[i].get<double>() > std::numeric_limits<T>::max()) {
                    Fail(where_ + "." + key + " must be a list of " + std::to_string(N) + " integers");
                }
            }
            out[i] = v[i].get<T>();
        }
        return out;
    }

    const std::string& where() const { return where_; }
    [[noreturn]] static void Fail(const std::string& message) { ThrowBadInput(message); }

private:
    const Json& j_;
    std::string where_;
};

Json CameraToJson(const scene::CameraIntrinsics& k) {
    return Json{{"name", k.name}, {"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy},
                {"distortion_model", scene::DistortionModelName(k.distortion)},
                {"distortion_coeffs", Array(k.coeffs)}};
}

Json ImageToJson(const ImageRecord& im) {
    Json j{{"id", im.id},
                {"file_name", im.file_name},
                {"width", im.width},
                {"height", im.height},
                {"depth_file_name", im.depth_file_name},
                {"depth_unit_m", im.depth_unit_m},
                {"depth_model", im.depth_model},
                {"instances_file_name", im.instances_file_name},
                {"frame_index", im.frame_index},
                {"seed", im.seed},
                {"camera", CameraToJson(im.camera)},
                {"world_from_camera", Array(im.world_from_camera)}};
    j["depth_alignment"] = im.depth_alignment;
    if (im.depth_camera) {
        Json k = CameraToJson(*im.depth_camera);
        k["width"] = im.depth_camera->width;
        k["height"] = im.depth_camera->height;
        j["depth_camera"] = k;
        j["color_from_depth"] = Array(im.color_from_depth);
    }
    Json draws = Json::object();
    for (const auto& [path, value] : im.draws) draws[path] = value;
    j["draws"] = draws;
    Json instances = Json::array();
    for (const InstanceRecord& r : im.instances) {
        Json e{{"instance_id", r.instance_id}, {"category_id", r.category_id}};
        if (r.fruit_instance_id) e["fruit_instance_id"] = r.fruit_instance_id;
        instances.push_back(e);
    }
    j["instances"] = instances;
    return j;
}

Json AnnotationToJson(const AnnotationRecord& a) {
    Json kp = Json::array();
    for (const Keypoint& k : a.keypoints) kp.insert(kp.end(), {k.u, k.v, k.visibility});
    int num_keypoints = 0;
    for (const Keypoint& k : a.keypoints) num_keypoints += k.visibility > 0;
    Json j{{"id", a.id},
           {"image_id", a.image_id},
           {"category_id", a.category_id},
           {"iscrowd", 0},
           {"instance_id", a.instance_id},
           {"segmentation", {{"size", {a.segmentation.height, a.segmentation.width}},
                             {"counts", ToCompressedString(a.segmentation.counts)}}},
           {"area", a.area},
           {"bbox", a.bbox},
           {"bbox_amodal", a.bbox_amodal},
           {"area_amodal", a.area_amodal},
           {"visib_fract", a.visib_fract},
           {"keypoints", kp},
           {"num_keypoints", num_keypoints}};
    if (a.fruit) {
        const FruitLabel& f = *a.fruit;
        j["stem_to_tip"] = Array(f.stem_to_tip);
        j["stem_to_tip_world"] = Array(f.stem_to_tip_world);
        j["azimuth_deg"] = f.azimuth_deg;
        j["elevation_deg"] = f.elevation_deg;
        j["stem_cam"] = Array(f.stem_cam);
        j["tip_cam"] = Array(f.tip_cam);
        j["cam_R_m2c"] = Array(f.cam_R_m2c);
        j["cam_t_m2c"] = Array(f.cam_t_m2c);
        j["model_size_m"] = Array(f.model_size_m);
        j["asset"] = f.asset;
        Json fruit{{"length_m", f.length_m}, {"width_m", f.width_m}};
        for (const auto& [key, value] : f.labels) fruit[key] = value;
        for (const auto& [key, value] : f.numbers) fruit[key] = value;
        j["fruit"] = fruit;
    }
    if (a.peduncle) {
        const PeduncleLabel& p = *a.peduncle;
        if (p.fruit_annotation_id) j["fruit_annotation_id"] = p.fruit_annotation_id;
        j["picking_offset_m"] = p.picking_offset_m;
        j["peduncle_axis"] = Array(p.peduncle_axis);
        j["calyx_cam"] = Array(p.calyx_cam);
        j["picking_point_cam"] = Array(p.picking_point_cam);
    }
    return j;
}

scene::CameraIntrinsics CameraFromJson(const In& in, int width, int height) {
    scene::CameraIntrinsics k;
    k.name = in.Get<std::string>("name");
    k.width = width;
    k.height = height;
    k.fx = in.Get<double>("fx");
    k.fy = in.Get<double>("fy");
    k.cx = in.Get<double>("cx");
    k.cy = in.Get<double>("cy");
    const auto model = scene::ParseDistortionModel(in.Get<std::string>("distortion_model"));
    if (!model) In::Fail(in.where() + ".distortion_model is not one of none, brown_conrady, inverse_brown_conrady");
    k.distortion = *model;
    k.coeffs = in.Fixed<5>("distortion_coeffs");
    return k;
}

ImageRecord ImageFromJson(const In& in) {
    ImageRecord im;
    im.id = in.Get<int64_t>("id");
    im.file_name = in.Get<std::string>("file_name");
    im.width = in.Get<int>("width");
    im.height = in.Get<int>("height");
    im.depth_file_name = in.Get<std::string>("depth_file_name");
    im.depth_unit_m = in.Get<double>("depth_unit_m");
    im.depth_model = in.Get<std::string>("depth_model");
    im.instances_file_name = in.Get<std::string>("instances_file_name");
    im.frame_index = in.Get<int64_t>("frame_index");
    im.seed = in.Get<uint64_t>("seed");
    im.camera = CameraFromJson(in.Sub("camera"), im.width, im.height);
    im.world_from_camera = in.Fixed<16>("world_from_camera");
    // Absent from datasets written before the key existed: their depth was on the colour grid.
    if (in.Has("depth_alignment")) im.depth_alignment = in.Get<std::string>("depth_alignment");
    if (in.Has("depth_camera")) {
        const In k = in.Sub("depth_camera");
        im.depth_camera = CameraFromJson(k, k.Get<int>("width"), k.Get<int>("height"));
        im.color_from_depth = in.Fixed<16>("color_from_depth");
    }
    // Absent from datasets written before the key existed.
    if (in.Has("draws")) {
        const In draws = in.Sub("draws");
        for (const auto& [path, value] : in.At("draws").items()) {
            im.draws.emplace_back(path, draws.Get<double>(path.c_str()));
        }
    }
    if (in.Has("instances")) {  // version 2
        const Json& list = in.At("instances");
        if (!list.is_array()) In::Fail(in.where() + ".instances must be a list");
        for (size_t i = 0; i < list.size(); ++i) {
            const In e(list[i], in.where() + ".instances[" + std::to_string(i) + "]");
            InstanceRecord r{e.Get<int>("instance_id"), e.Get<int>("category_id")};
            if (e.Has("fruit_instance_id")) r.fruit_instance_id = e.Get<int>("fruit_instance_id");
            im.instances.push_back(r);
        }
    }
    return im;
}

AnnotationRecord AnnotationFromJson(const In& in) {
    AnnotationRecord a;
    a.id = in.Get<int64_t>("id");
    a.image_id = in.Get<int64_t>("image_id");
    a.category_id = in.Get<int>("category_id");
    a.instance_id = in.Get<int>("instance_id");
    const In seg = in.Sub("segmentation");
    const auto size = seg.Fixed<2, int>("size");
    const auto rle = FromCompressedString(seg.Get<std::string>("counts"), size[0], size[1]);
    if (!rle) In::Fail(seg.where() + ".counts is not a valid compressed RLE of size " + std::to_string(size[0]) + "x" + std::to_string(size[1]));
    a.segmentation = *rle;
    a.area = in.Get<int64_t>("area");
    a.bbox = in.Fixed<4, int>("bbox");
    a.bbox_amodal = in.Fixed<4, int>("bbox_amodal");
    if (in.Has("area_amodal")) a.area_amodal = in.Get<int64_t>("area_amodal");  // version 2
    a.visib_fract = in.Get<double>("visib_fract");
    const Json& kp = in.At("keypoints");
    if (!kp.is_array() || kp.size() % 3 != 0) In::Fail(in.where() + ".keypoints must be a list of u, v, flag triples");
    for (size_t i = 0; i < kp.size(); i += 3) {
        if (!kp[i].is_number() || !kp[i + 1].is_number() || !kp[i + 2].is_number_integer()) {
            In::Fail(in.where() + ".keypoints must be a list of u, v, flag triples");
        }
        const int64_t flag = kp[i + 2].get<int64_t>();
        if (flag < 0 || flag > 2) In::Fail(in.where() + ".keypoints' flags must be 0, 1 or 2");
        a.keypoints.push_back({kp[i].get<double>(), kp[i + 1].get<double>(), static_cast<int>(flag)});
    }
    if (in.Has("stem_to_tip")) {
        FruitLabel f;
        f.stem_to_tip = in.Fixed<3>("stem_to_tip");
        f.stem_to_tip_world = in.Fixed<3>("stem_to_tip_world");
        f.azimuth_deg = in.Get<double>("azimuth_deg");
        f.elevation_deg = in.Get<double>("elevation_deg");
        f.stem_cam = in.Fixed<3>("stem_cam");
        f.tip_cam = in.Fixed<3>("tip_cam");
        f.cam_R_m2c = in.Fixed<9>("cam_R_m2c");
        f.cam_t_m2c = in.Fixed<3>("cam_t_m2c");
        f.model_size_m = in.Fixed<3>("model_size_m");
        f.asset = in.Get<std::string>("asset");
        const In fruit = in.Sub("fruit");
        f.length_m = fruit.Get<double>("length_m");
        f.width_m = fruit.Get<double>("width_m");
        for (const auto& [key, value] : in.At("fruit").items()) {
            if (key == "length_m" || key == "width_m") continue;
            if (value.is_string()) {
                f.labels.emplace_back(key, value.get<std::string>());
            } else if (value.is_number()) {
                f.numbers.emplace_back(key, value.get<double>());
            } else {
                In::Fail(fruit.where() + "." + key + " must be a string or a number");
            }
        }
        a.fruit = f;
    }
    if (in.Has("peduncle_axis")) {  // version 2
        PeduncleLabel p;
        if (in.Has("fruit_annotation_id")) p.fruit_annotation_id = in.Get<int64_t>("fruit_annotation_id");
        p.picking_offset_m = in.Get<double>("picking_offset_m");
        p.peduncle_axis = in.Fixed<3>("peduncle_axis");
        p.calyx_cam = in.Fixed<3>("calyx_cam");
        p.picking_point_cam = in.Fixed<3>("picking_point_cam");
        a.peduncle = p;
    }
    return a;
}

// DATASET.md version 2's categories: every scene::Category, the annotated ones with their
// keypoints (scene::ModelKeypoints' order).
Json CategoriesJson() {
    Json out = Json::array();
    for (int id = 1; id <= scene::kCategoryCount; ++id) {
        const auto c = static_cast<scene::Category>(id);
        Json j{{"id", id}, {"name", scene::CategoryName(c)}, {"supercategory", scene::CategorySupercategory(c)}};
        const std::span<const char* const> names = scene::KeypointNames(c);
        if (!names.empty()) {
            j["keypoints"] = Json(std::vector<std::string>(names.begin(), names.end()));
            Json skeleton = Json::array();  // each keypoint joined to the next
            for (size_t k = 1; k < names.size(); ++k) skeleton.push_back({k, k + 1});
            j["skeleton"] = skeleton;
        }
        out.push_back(j);
    }
    return out;
}

Json Parse(const std::string& text, const std::string& source) {
    try {
        return Json::parse(text);
    } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e999
        ThrowBadInput(source + ": not valid JSON: " + e.what());
    }
}

}  // namespace

std::string FrameRecordToJson(const FrameRecord& frame) {
    Json annotations = Json::array();
    for (const AnnotationRecord& a : frame.annotations) annotations.push_back(AnnotationToJson(a));
    return Json{{"image", ImageToJson(frame.image)}, {"annotations", annotations}}.dump();
}

FrameRecord FrameRecordFromJson(const std::string& text, const std::string& source) {
    const Json j = Parse(text, source);
    const In in(j, source);
    FrameRecord f;
    f.image = ImageFromJson(in.Sub("image"));
    const Json& list = in.At("annotations");
    if (!list.is_array()) In::Fail(source + ".annotations must be a list");
    for (size_t i = 0; i < list.size(); ++i) {
        f.annotations.push_back(AnnotationFromJson(In(list[i], source + ".annotations[" + std::to_string(i) + "]")));
    }
    return f;
}

std::string DatasetToJson(const Dataset& d) {
    Json images = Json::array(), annotations = Json::array();
    for (const FrameRecord& f : d.frames) {
        images.push_back(ImageToJson(f.image));
        for (const AnnotationRecord& a : f.annotations) annotations.push_back(AnnotationToJson(a));
    }
    const Json j{
        {"info", {{"description", d.info.description}, {"version", BERRYSYNTH_VERSION},
                  {"format_version", d.info.format_version}, {"generator", d.info.generator},
                  {"date_created", d.info.date_created}, {"seed", d.info.seed},
                  {"scene_spec_sha256", d.info.scene_spec_sha256}}},
        {"licenses", Json::array({{{"id", 1}, {"name", "CC0-1.0 (synthetic data)"}, {"url", ""}}})},
        {"categories", CategoriesJson()},
        {"images", images},
        {"annotations", annotations}};
    return j.dump(1);
}

Dataset DatasetFromJson(const std::string& text, const std::string& source) {
    const Json j = Parse(text, source);
    const In root(j, source);
    Dataset d;
    const In info = root.Sub("info");
    d.info.description = info.Get<std::string>("description");
    d.info.generator = info.Get<std::string>("generator");
    d.info.date_created = info.Get<std::string>("date_created");
    d.info.seed = info.Get<uint64_t>("seed");
    d.info.scene_spec_sha256 = info.Get<std::string>("scene_spec_sha256");
    d.info.format_version = info.Get<int>("format_version");
    const Json& images = root.At("images");
    const Json& annotations = root.At("annotations");
    if (!images.is_array()) In::Fail(source + ".images must be a list");
    if (!annotations.is_array()) In::Fail(source + ".annotations must be a list");
    std::map<int64_t, size_t> frame_of_image;
    for (size_t i = 0; i < images.size(); ++i) {
        FrameRecord f;
        f.image = ImageFromJson(In(images[i], source + ".images[" + std::to_string(i) + "]"));
        if (!frame_of_image.emplace(f.image.id, d.frames.size()).second) {
            In::Fail(source + ".images[" + std::to_string(i) + "]: duplicate image id " + std::to_string(f.image.id));
        }
        d.frames.push_back(std::move(f));
    }
    for (size_t i = 0; i < annotations.size(); ++i) {
        const std::string where = source + ".annotations[" + std::to_string(i) + "]";
        AnnotationRecord a = AnnotationFromJson(In(annotations[i], where));
        auto it = frame_of_image.find(a.image_id);
        if (it == frame_of_image.end()) In::Fail(where + ": image_id " + std::to_string(a.image_id) + " names no image");
        d.frames[it->second].annotations.push_back(std::move(a));
    }
    return d;
}

Dataset ReadDataset(const std::filesystem::path& dataset_dir) {
    const std::filesystem::path path = dataset_dir / "annotations.json";
    std::error_code ec;
    if (!std::filesystem::exists(path, ec) &&
        std::filesystem::is_regular_file(dataset_dir / ".berrysynth" / "run.json", ec)) {
        const RunManifest manifest = ReadRunManifest(dataset_dir);
        Dataset d = JoinFrames(dataset_dir, manifest, CommittedFrames(dataset_dir));
        d.unfinished = RunProgress{static_cast<int64_t>(d.frames.size()), manifest.frame_count};
        return d;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) ThrowBadInput(path.string() + ": cannot read (is this a berrysynth dataset folder?)");
    std::stringstream text;
    text << in.rdbuf();
    return DatasetFromJson(text.str(), path.string());
}

std::string UnfinishedRunNote(const std::filesystem::path& dataset_dir, const RunProgress& progress) {
    return dataset_dir.string() + ": unfinished run: " + std::to_string(progress.finished) + " of " +
           std::to_string(progress.frame_count) +
           " frames finished (annotations.json is written when `render --resume` completes it)";
}

}  // namespace berrysynth::exporters
