#include "exporters/analysis/validator.h"

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "exporters/annotator.h"
#include "exporters/coco_json.h"
#include "exporters/dataset_writer.h"
#include "scene/error.h"
#include "scene/frame.h"
#include "scene/orientation.h"
#include "scene/parallel.h"

namespace berrysynth::analysis {
namespace fs = std::filesystem;
namespace {

constexpr double kUnitTolerance = 1e-6;
// Depth pixels are 1 mm steps: a back-projected point may sit half a unit off the surface.
constexpr double kOnFruitToleranceM = 0.0015;

template <typename T>
std::string Str(const T& values) {
    std::ostringstream s;
    s << "[";
    for (size_t i = 0; i < values.size(); ++i) s << (i ? ", " : "") << values[i];
    s << "]";
    return s.str();
}

Eigen::Vector3d Vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

// Pixels per instance id: one row-major pass over the map for all of a frame's annotations.
std::vector<int64_t> CountIds(const cv::Mat& ids) {
    std::vector<int64_t> count(65536, 0);
    for (int y = 0; y < ids.rows; ++y) {
        const uint16_t* row = ids.ptr<uint16_t>(y);
        for (int x = 0; x < ids.cols; ++x) ++count[row[x]];
    }
    return count;
}

// Whether `rle` is exactly ids == id: as many pixels as the map has of `id`, each of them `id`.
// Costs the mask's area, where re-encoding the map would cost a column-major pass per fruit.
bool SameMask(const exporters::Rle& rle, const cv::Mat& ids, uint16_t id, int64_t id_pixels) {
    int64_t total = 0;
    for (uint32_t c : rle.counts) total += c;
    if (total != static_cast<int64_t>(ids.total()) || rle.Area() != id_pixels) return false;
    int64_t at = 0;
    for (size_t i = 0; i < rle.counts.size(); ++i) {
        if (i % 2 == 1) {
            for (int64_t p = at; p < at + rle.counts[i]; ++p) {
                if (ids.at<uint16_t>(static_cast<int>(p % ids.rows), static_cast<int>(p / ids.rows)) != id) return false;
            }
        }
        at += rle.counts[i];
    }
    return true;
}

class FrameChecker {
public:
    // `labels`: the file that holds the frame's labels, for the problems found in them.
    FrameChecker(const fs::path& dir, const exporters::FrameRecord& frame, std::string labels, std::vector<Problem>& out)
        : dir_(dir), frame_(frame), labels_(std::move(labels)), out_(out) {}

    void Run() {
        const exporters::ImageRecord& im = frame_.image;
        if (im.id != im.frame_index + 1) Report(im.file_name, im.id, "image id", "frame_index + 1 = " + std::to_string(im.frame_index + 1), std::to_string(im.id));
        const bool raw_depth = im.depth_alignment == "depth";
        if (!raw_depth && im.depth_alignment != "aligned_to_color") Report(labels_, im.id, "depth_alignment", "aligned_to_color or depth", im.depth_alignment);
        if (raw_depth != im.depth_camera.has_value()) Report(labels_, im.id, "depth_camera", raw_depth ? "present with depth_alignment depth" : "absent unless depth_alignment is depth", raw_depth ? "absent" : "present");
        const cv::Size size(im.width, im.height);
        CheckRgb(im.file_name, size);
        // A raw depth stream has the depth imager's own size.
        const cv::Mat depth = Load(im.depth_file_name, CV_16UC1, im.depth_camera ? cv::Size(im.depth_camera->width, im.depth_camera->height) : size);
        const cv::Mat ids = Load(im.instances_file_name, CV_16UC1, size);
        if (ids.empty()) return;
        const std::vector<int64_t> id_pixels = CountIds(ids);
        CheckInstances(id_pixels);
        for (const exporters::AnnotationRecord& a : frame_.annotations) CheckAnnotation(a, ids, id_pixels, depth);
    }

private:
    void Report(const std::string& file, long long id, const std::string& what, const std::string& expected = "",
                const std::string& found = "") {
        out_.push_back({file, id, what, expected, found});
    }

    // No label depends on the colours, so a PNG is checked from its header and trailer rather
    // than decoded (decoding was a third of the validator's time); JPEG is decoded.
    void CheckRgb(const std::string& name, const cv::Size& size) {
        if (!name.ends_with(".png")) {
            Load(name, CV_8UC3, size);
            return;
        }
        std::ifstream in(dir_ / name, std::ios::binary);
        if (!in) {
            Report(name, frame_.image.id, "file is missing");
            return;
        }
        unsigned char head[26] = {}, tail[8] = {};
        in.read(reinterpret_cast<char*>(head), sizeof head);
        const bool whole_head = in.gcount() == sizeof head;
        in.seekg(-12, std::ios::end);
        in.read(reinterpret_cast<char*>(tail), sizeof tail);
        static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
        if (!whole_head || !in || std::memcmp(head, kSignature, 8) != 0 || std::memcmp(head + 12, "IHDR", 4) != 0 ||
            std::memcmp(tail + 4, "IEND", 4) != 0) {
            Report(name, frame_.image.id, "cannot be decoded as an image (not a PNG, or truncated)");
            return;
        }
        const auto be32 = [](const unsigned char* p) { return (p[0] << 24) | (p[1] << 16) | (p[2] << 8) | p[3]; };
        const cv::Size found(be32(head + 16), be32(head + 20));
        const int bit_depth = head[24], colour_type = head[25];
        // What cv::imread(IMREAD_UNCHANGED) would give: palette images decode to 3 channels.
        const int channels = colour_type == 0 ? 1 : colour_type == 4 ? 2 : colour_type == 6 ? 4 : 3;
        const int type = CV_MAKETYPE(bit_depth == 16 ? CV_16U : CV_8U, channels);
        if (type != CV_8UC3) {
            Report(name, frame_.image.id, "pixel type", cv::typeToString(CV_8UC3), cv::typeToString(type) + " (wrong bit depth or channel count)");
        } else if (found != size) {
            Report(name, frame_.image.id, "size", std::to_string(size.width) + "x" + std::to_string(size.height), std::to_string(found.width) + "x" + std::to_string(found.height));
        }
    }

    cv::Mat Load(const std::string& name, int type, const cv::Size& size) {
        const fs::path path = dir_ / name;
        if (!fs::is_regular_file(path)) {
            Report(name, frame_.image.id, "file is missing");
            return {};
        }
        cv::Mat m = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
        if (m.empty()) {
            Report(name, frame_.image.id, "cannot be decoded as an image");
            return {};
        }
        if (m.type() != type) {
            Report(name, frame_.image.id, "pixel type", cv::typeToString(type), cv::typeToString(m.type()) + " (wrong bit depth or channel count)");
            return {};
        }
        if (m.size() != size) {
            Report(name, frame_.image.id, "size", std::to_string(size.width) + "x" + std::to_string(size.height), std::to_string(m.cols) + "x" + std::to_string(m.rows));
            return {};
        }
        return m;
    }

    void Near(long long id, const std::string& what, const Eigen::VectorXd& expected, const Eigen::VectorXd& found, double tolerance) {
        if ((expected - found).cwiseAbs().maxCoeff() <= tolerance) return;
        std::ostringstream e, f;
        e << expected.transpose().format(Eigen::IOFormat(8, Eigen::DontAlignCols, ", ", ", ", "", "", "[", "]"));
        f << found.transpose().format(Eigen::IOFormat(8, Eigen::DontAlignCols, ", ", ", ", "", "", "[", "]"));
        Report(labels_, id, what, e.str(), f.str());
    }

    // images[].instances (format version 2; absent before): exactly the map's ids, ascending,
    // each with a category, fruit_instance_id on peduncles alone.
    void CheckInstances(const std::vector<int64_t>& id_pixels) {
        const exporters::ImageRecord& im = frame_.image;
        if (im.instances.empty()) return;
        const std::string file = "annotations.json";
        std::vector<int> in_map, listed;
        for (size_t id = 1; id < id_pixels.size(); ++id) {
            if (id_pixels[id] > 0) in_map.push_back(static_cast<int>(id));
        }
        for (const exporters::InstanceRecord& r : im.instances) {
            listed.push_back(r.instance_id);
            const std::string what = "instances: instance " + std::to_string(r.instance_id);
            if (r.category_id < 1 || r.category_id > scene::kCategoryCount) {
                Report(file, im.id, what + " category_id", "1-" + std::to_string(scene::kCategoryCount), std::to_string(r.category_id));
            }
            const bool peduncle = r.category_id == static_cast<int>(scene::Category::kPeduncle);
            if (peduncle != (r.fruit_instance_id != 0)) {
                Report(file, im.id, what + " fruit_instance_id", peduncle ? "its fruit's id" : "absent (not a peduncle)", std::to_string(r.fruit_instance_id));
            }
            const exporters::InstanceRecord* fruit = Instance(r.fruit_instance_id);
            if (peduncle && fruit && fruit->category_id != static_cast<int>(scene::Category::kFruit)) {
                Report(file, im.id, what + " fruit_instance_id", "a strawberry's id", std::to_string(r.fruit_instance_id) + " (category " + std::to_string(fruit->category_id) + ")");
            }
        }
        if (listed != in_map) Report(file, im.id, "instances", "the ids of " + im.instances_file_name + " ascending: " + Str(in_map), Str(listed));
    }

    const exporters::InstanceRecord* Instance(int instance_id) const {
        for (const exporters::InstanceRecord& r : frame_.image.instances) {
            if (r.instance_id == instance_id) return &r;
        }
        return nullptr;
    }

    // DATASET.md's own parts of an instance: a fruit's peduncle, a peduncle's fruit.
    bool OwnPart(const exporters::AnnotationRecord& a, uint16_t id) const {
        if (id == a.instance_id) return true;
        const exporters::InstanceRecord* self = Instance(a.instance_id);
        const exporters::InstanceRecord* other = Instance(id);
        if (!self || !other) return false;
        return self->fruit_instance_id == id || other->fruit_instance_id == a.instance_id;
    }

    // A visible keypoint (flag 2) lies on its own instance or its own parts: at its pixel or,
    // at silhouettes, one pixel beside it; two for a peduncle's, whose stalk is often thinner
    // than a pixel and so sampled sparsely by pixel centres.
    void CheckVisibleOnOwn(const exporters::AnnotationRecord& a, const std::string& name, const exporters::Keypoint& k, const cv::Mat& ids) {
        if (k.visibility != 2) return;
        const int reach = a.peduncle ? 2 : 1;
        const int u = static_cast<int>(std::lround(k.u)), v = static_cast<int>(std::lround(k.v));
        for (int y = std::max(0, v - reach); y <= std::min(ids.rows - 1, v + reach); ++y) {
            for (int x = std::max(0, u - reach); x <= std::min(ids.cols - 1, u + reach); ++x) {
                if (OwnPart(a, ids.at<uint16_t>(y, x))) return;
            }
        }
        Report("annotations.json", a.id, name + " keypoint flagged visible", "its own instance or parts within " + std::to_string(reach) + " px of (" + std::to_string(u) + ", " + std::to_string(v) + ") in " + frame_.image.instances_file_name, "other ids only");
    }

    // A peduncle's own keys: its fruit's annotation, a unit axis, the keypoints where its points
    // project (the end has no recorded point: its flag is checked against the map only).
    void CheckPeduncle(const exporters::AnnotationRecord& a, const cv::Mat& ids) {
        const std::string file = "annotations.json";
        if (!a.peduncle || a.keypoints.size() != 3) {
            Report(file, a.id, "a peduncle annotation needs peduncle_axis, calyx_cam, picking_point_cam, picking_offset_m and 3 keypoints");
            return;
        }
        const exporters::PeduncleLabel& p = *a.peduncle;
        const exporters::InstanceRecord* self = Instance(a.instance_id);
        const int fruit_id = self ? self->fruit_instance_id : 0;
        const exporters::AnnotationRecord* fruit = nullptr;
        for (const exporters::AnnotationRecord& b : frame_.annotations) {
            if (b.category_id == static_cast<int>(scene::Category::kFruit) && b.instance_id == fruit_id) fruit = &b;
        }
        const int64_t expected = fruit ? fruit->id : 0;
        if (!frame_.image.instances.empty() && p.fruit_annotation_id != expected) {
            Report(file, a.id, "fruit_annotation_id", fruit ? std::to_string(expected) + " (the annotation of fruit instance " + std::to_string(fruit_id) + ")" : "absent (its fruit shows no pixel)", std::to_string(p.fruit_annotation_id));
        }
        Near(a.id, "|peduncle_axis|", Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, Vec(p.peduncle_axis).norm()), kUnitTolerance);
        const double along = (Vec(p.picking_point_cam) - Vec(p.calyx_cam)).norm();
        if (along > p.picking_offset_m + kUnitTolerance) Report(file, a.id, "picking_point_cam", "at most picking_offset_m = " + std::to_string(p.picking_offset_m) + " m from calyx_cam (on the stalk)", std::to_string(along) + " m");
        const auto names = scene::KeypointNames(scene::Category::kPeduncle);
        CheckKeypoint(a, names[0], a.keypoints[0], Vec(p.calyx_cam));
        CheckKeypoint(a, names[1], a.keypoints[1], Vec(p.picking_point_cam));
        for (int k = 0; k < 3; ++k) CheckVisibleOnOwn(a, names[k], a.keypoints[k], ids);
    }

    // A keypoint is where its camera-frame point projects; 0 exactly outside the image.
    void CheckKeypoint(const exporters::AnnotationRecord& a, const std::string& name, const exporters::Keypoint& found, const Eigen::Vector3d& point) {
        const exporters::Keypoint expected = exporters::MakeKeypoint(frame_.image, point, found.visibility == 2);
        Near(a.id, name + " keypoint (u, v)", Eigen::Vector2d(expected.u, expected.v), Eigen::Vector2d(found.u, found.v), 1e-6);
        if (expected.visibility != found.visibility) {
            Report("annotations.json", a.id, name + " keypoint visibility", expected.visibility == 0 ? "0 (outside the image)" : "1 or 2 (inside the image)", std::to_string(found.visibility));
        }
    }

    void CheckAnnotation(const exporters::AnnotationRecord& a, const cv::Mat& ids, const std::vector<int64_t>& id_pixels, const cv::Mat& depth) {
        const exporters::ImageRecord& im = frame_.image;
        const std::string& file = labels_;
        if (a.id < 1) Report(file, a.id, "id must be >= 1 (pycocotools never matches id 0)");
        const bool is_fruit = a.category_id == static_cast<int>(scene::Category::kFruit);
        if (!is_fruit && a.category_id != static_cast<int>(scene::Category::kPeduncle)) {
            Report(file, a.id, "category_id", "1 (strawberry) or 3 (peduncle)", std::to_string(a.category_id));
        }
        const exporters::InstanceRecord* instance = Instance(a.instance_id);
        if (!im.instances.empty() && instance && instance->category_id != a.category_id) {
            Report(file, a.id, "category_id", std::to_string(instance->category_id) + " (its instance's in images[].instances)", std::to_string(a.category_id));
        }
        if (a.segmentation.height != im.height || a.segmentation.width != im.width) {
            Report(file, a.id, "segmentation size", "[" + std::to_string(im.height) + ", " + std::to_string(im.width) + "]", "[" + std::to_string(a.segmentation.height) + ", " + std::to_string(a.segmentation.width) + "]");
            return;
        }
        const uint16_t id = static_cast<uint16_t>(a.instance_id);
        if (a.instance_id != id || !SameMask(a.segmentation, ids, id, id_pixels[id])) {
            const cv::Mat diff = Decode(exporters::EncodeLabel(ids, id)) != Decode(a.segmentation);
            Report(file, a.id, "segmentation", im.instances_file_name + " == " + std::to_string(a.instance_id), "a mask that differs on " + std::to_string(cv::countNonZero(diff)) + " pixels");
        }
        const int64_t area = a.segmentation.Area();
        if (a.area != area) Report(file, a.id, "area", std::to_string(area) + " (mask pixel count)", std::to_string(a.area));
        const auto box = a.segmentation.Bbox();
        const std::array<int, 4> bbox = box ? std::array<int, 4>{box->x, box->y, box->width, box->height} : std::array<int, 4>{};
        if (a.bbox != bbox) Report(file, a.id, "bbox", Str(bbox), Str(a.bbox));
        const cv::Rect amodal(a.bbox_amodal[0], a.bbox_amodal[1], a.bbox_amodal[2], a.bbox_amodal[3]);
        const cv::Rect visible(bbox[0], bbox[1], bbox[2], bbox[3]);
        if ((amodal & visible) != visible || (amodal & cv::Rect(0, 0, im.width, im.height)) != amodal) {
            Report(file, a.id, "bbox_amodal", "a box containing bbox " + Str(bbox) + " inside the image", Str(a.bbox_amodal));
        }
        if (!(a.visib_fract >= 0 && a.visib_fract <= 1)) Report(file, a.id, "visib_fract", "a number in [0, 1]", std::to_string(a.visib_fract));
        // Format version 2 records the amodal mask's pixel count (0 = version 1, not recorded).
        if (a.area_amodal != 0) {
            if (a.area > a.area_amodal) Report(file, a.id, "area_amodal", ">= area " + std::to_string(a.area), std::to_string(a.area_amodal));
            const double fract = exporters::VisibleFraction(a.area, a.area_amodal);
            if (a.area <= a.area_amodal && a.visib_fract != fract) Report(file, a.id, "visib_fract", "area / area_amodal = " + std::to_string(fract), std::to_string(a.visib_fract));
        }
        if (!is_fruit) {
            CheckPeduncle(a, ids);
            return;
        }
        if (!a.fruit || a.keypoints.size() != 2) {
            Report(file, a.id, "a strawberry annotation needs stem_to_tip, the other fruit keys and 2 keypoints");
            return;
        }
        const exporters::FruitLabel& f = *a.fruit;
        const Eigen::Vector3d v = Vec(f.stem_to_tip), stem = Vec(f.stem_cam), tip = Vec(f.tip_cam);
        Near(a.id, "|stem_to_tip|", Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, v.norm()), kUnitTolerance);
        Near(a.id, "|stem_to_tip_world|", Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, Vec(f.stem_to_tip_world).norm()), kUnitTolerance);
        Near(a.id, "stem_to_tip vs normalize(tip_cam - stem_cam)", (tip - stem).normalized(), v, kUnitTolerance);
        const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> r(f.cam_R_m2c.data());
        Near(a.id, "cam_R_m2c orthonormal (R R^T)", Eigen::Matrix3d::Identity().reshaped(), (r * r.transpose()).reshaped(), kUnitTolerance);
        Near(a.id, "stem_to_tip vs cam_R_m2c third column", r.col(2), v, kUnitTolerance);
        const Eigen::Matrix<double, 4, 4, Eigen::RowMajor> wfc(im.world_from_camera.data());
        Near(a.id, "stem_to_tip_world vs world_from_camera * stem_to_tip", wfc.topLeftCorner<3, 3>() * v, Vec(f.stem_to_tip_world), kUnitTolerance);
        Near(a.id, "azimuth_deg", Eigen::VectorXd::Constant(1, scene::AzimuthDeg(v)), Eigen::VectorXd::Constant(1, f.azimuth_deg), 1e-6);
        Near(a.id, "elevation_deg", Eigen::VectorXd::Constant(1, scene::ElevationDeg(v)), Eigen::VectorXd::Constant(1, f.elevation_deg), 1e-6);
        // Flags are geometric (a ray cast the files cannot repeat): the position, whether the
        // point is inside the image, and that a visible one lies on its own pixels are checked.
        const auto names = scene::KeypointNames(scene::Category::kFruit);
        CheckKeypoint(a, names[0], a.keypoints[0], stem);
        CheckKeypoint(a, names[1], a.keypoints[1], tip);
        CheckVisibleOnOwn(a, names[0], a.keypoints[0], ids);
        CheckVisibleOnOwn(a, names[1], a.keypoints[1], ids);
        // Modelled stereo depth has flying pixels and noise by design: only ideal depth must lie
        // exactly on the fruit.
        if (!depth.empty() && im.depth_model == "ideal" && !im.depth_camera) CheckDepthOnFruit(a, ids, depth);
    }

    // Back-projects the fruit's visible depth pixels: each must lie inside its model's box.
    void CheckDepthOnFruit(const exporters::AnnotationRecord& a, const cv::Mat& ids, const cv::Mat& depth) {
        const exporters::ImageRecord& im = frame_.image;
        const exporters::FruitLabel& f = *a.fruit;
        const Eigen::Vector3d centre = Vec(f.cam_t_m2c) / 1000.0;
        const double radius = 0.5 * Vec(f.model_size_m).norm() + kOnFruitToleranceM;
        int64_t off = 0, checked = 0;
        const int x0 = a.bbox[0], y0 = a.bbox[1];
        for (int y = y0; y < y0 + a.bbox[3]; ++y) {
            for (int x = x0; x < x0 + a.bbox[2]; ++x) {
                if (ids.at<uint16_t>(y, x) != a.instance_id || depth.at<uint16_t>(y, x) == 0) continue;
                const Eigen::Vector3d p = depth.at<uint16_t>(y, x) * im.depth_unit_m * im.camera.Unproject({x, y});
                ++checked;
                off += (p - centre).norm() > radius;
            }
        }
        if (off > 0) {
            Report(im.depth_file_name, a.id, std::to_string(off) + " of " + std::to_string(checked) + " visible depth pixels lie off the fruit (farther than " + std::to_string(radius) + " m from its centre)");
        }
    }

    const fs::path& dir_;
    const exporters::FrameRecord& frame_;
    const std::string labels_;
    std::vector<Problem>& out_;
};

}  // namespace

std::string Problem::ToString() const {
    return file + (id != 0 ? ": id " + std::to_string(id) : "") + ": " + what +
           (expected.empty() && found.empty() ? "" : ": expected " + expected + ", found " + found);
}

std::string ValidationReportToJson(const ValidationReport& report) {
    using Json = nlohmann::ordered_json;
    const auto text_or_null = [](const std::string& s) { return s.empty() ? Json(nullptr) : Json(s); };
    Json problems = Json::array();
    for (const Problem& p : report.problems) {
        problems.push_back({{"file", p.file},
                            {"id", p.id != 0 ? Json(p.id) : Json(nullptr)},
                            {"what", p.what},
                            {"expected", text_or_null(p.expected)},
                            {"found", text_or_null(p.found)}});
    }
    const Json unfinished = report.unfinished ? Json{{"finished", report.unfinished->finished},
                                                     {"frame_count", report.unfinished->frame_count}}
                                              : Json(nullptr);
    return Json{{"images", report.images}, {"annotations", report.annotations}, {"problems", problems},
                {"unfinished", unfinished}, {"ok", report.ok()}}
        .dump(1);
}

ValidationReport ValidateDataset(const fs::path& dir, int threads) {
    ValidationReport report;
    exporters::Dataset d;
    try {
        d = exporters::ReadDataset(dir);
    } catch (const Error& e) {
        report.problems.push_back({"annotations.json", 0, e.what()});
        return report;
    }
    report.unfinished = d.unfinished;
    const auto labels = [&](const exporters::FrameRecord& f) {
        return d.unfinished ? exporters::FrameRecordName(f.image.frame_index) : std::string("annotations.json");
    };
    std::map<int64_t, int> seen;
    for (const exporters::FrameRecord& f : d.frames) {
        ++report.images;
        for (const exporters::AnnotationRecord& a : f.annotations) {
            ++report.annotations;
            if (++seen[a.id] == 2) report.problems.push_back({labels(f), a.id, "duplicate annotation id"});
        }
    }
    std::vector<std::vector<Problem>> per_frame(d.frames.size());
    scene::ParallelFor(d.frames.size(), threads,
                       [&](size_t i) { FrameChecker(dir, d.frames[i], labels(d.frames[i]), per_frame[i]).Run(); });
    for (auto& p : per_frame) report.problems.insert(report.problems.end(), p.begin(), p.end());
    return report;
}

}  // namespace berrysynth::analysis
