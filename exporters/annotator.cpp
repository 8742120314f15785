#include "exporters/annotator.h"

#include <algorithm>
#include <cmath>

#include "scene/error.h"
#include "scene/orientation.h"

namespace berrysynth::exporters {
namespace {

std::array<double, 3> ToArray(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// A fruit annotation's pose and record (DATASET.md's fruit keys).
FruitLabel FruitLabelOf(const scene::FrameDescription& frame, const scene::Instance& inst,
                        const Eigen::Isometry3d& camera_from_object, const Eigen::Vector3d& stem_cam,
                        const Eigen::Vector3d& tip_cam) {
    const scene::Asset& asset = *inst.asset;
    FruitLabel f;
    const Eigen::Vector3d v = (tip_cam - stem_cam).normalized();
    f.stem_to_tip = ToArray(v);
    f.stem_to_tip_world = ToArray((frame.world_from_camera.linear() * v).normalized());
    f.azimuth_deg = scene::AzimuthDeg(v);
    f.elevation_deg = scene::ElevationDeg(v);
    f.stem_cam = ToArray(stem_cam);
    f.tip_cam = ToArray(tip_cam);
    const Eigen::Matrix3d r = camera_from_object.linear();
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) f.cam_R_m2c[3 * i + j] = r(i, j);
    }
    f.cam_t_m2c = ToArray(camera_from_object.translation() * 1000.0);
    f.model_size_m = ToArray(scene::ComputeBounds(asset.mesh).Size().cast<double>());
    f.asset = asset.name;
    f.length_m = asset.fruit.length_m;
    f.width_m = asset.fruit.width_m;
    f.labels = asset.fruit.labels;
    f.numbers = asset.fruit.numbers;
    f.numbers.insert(f.numbers.end(), inst.numbers.begin(), inst.numbers.end());
    return f;
}

}  // namespace

std::string FrameStem(int64_t frame_index) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%06lld", static_cast<long long>(frame_index));
    return buf;
}

cv::Mat QuantiseDepth(const cv::Mat& depth_m, double unit_m) {
    BERRYSYNTH_CHECK(depth_m.type() == CV_32F);
    cv::Mat out(depth_m.size(), CV_16U);
    for (int y = 0; y < depth_m.rows; ++y) {
        const float* in = depth_m.ptr<float>(y);
        uint16_t* o = out.ptr<uint16_t>(y);
        for (int x = 0; x < depth_m.cols; ++x) {
            const double units = std::round(in[x] / unit_m);
            // Depth that does not fit 16 bits is no depth (DATASET.md), never a saturated value.
            o[x] = in[x] > 0 && units <= 65535.0 ? static_cast<uint16_t>(std::max(units, 1.0)) : 0;
        }
    }
    return out;
}

bool SeenFirst(const renderer::KeypointHit& hit, uint16_t id, uint16_t part_id) {
    const bool own = hit.instance_id != 0 && (hit.instance_id == id || hit.instance_id == part_id);
    return own && std::abs(hit.hit_m - hit.point_m) <= kKeypointDepthToleranceM;
}

Keypoint MakeKeypoint(const ImageRecord& im, const Eigen::Vector3d& p_cam, bool seen_first) {
    const auto uv = im.camera.Project(p_cam);
    if (!uv || !im.camera.InImage(*uv)) return {0, 0, 0};
    return {uv->x(), uv->y(), seen_first ? 2 : 1};
}

std::array<double, 16> RowMajor(const Eigen::Isometry3d& t) {
    std::array<double, 16> out{};
    const Eigen::Matrix4d m = t.matrix();
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) out[4 * r + c] = m(r, c);
    }
    return out;
}

Eigen::Isometry3d FromRowMajor(const std::array<double, 16>& m) {
    Eigen::Isometry3d t;
    t.matrix() = Eigen::Matrix<double, 4, 4, Eigen::RowMajor>(m.data());
    return t;
}

double VisibleFraction(int64_t visible_px, int64_t amodal_px) {
    if (visible_px == 0) return 0;
    return static_cast<double>(visible_px) / static_cast<double>(amodal_px);
}

int64_t AmodalArea(const cv::Mat& instance_ids, uint16_t instance_id, const cv::Rect& visible_box,
                   const renderer::Silhouette& s) {
    int64_t outside = 0;
    for (int y = visible_box.y; y < visible_box.br().y; ++y) {
        const uint16_t* row = instance_ids.ptr<uint16_t>(y);
        for (int x = visible_box.x; x < visible_box.br().x; ++x) {
            if (row[x] != instance_id) continue;
            const cv::Point p(x, y);
            outside += !(s.bbox.contains(p) && s.mask.at<uint8_t>(p - s.bbox.tl()) != 0);
        }
    }
    return s.pixel_count + outside;
}

std::vector<double> FruitVisibleFractions(const scene::FrameDescription& frame,
                                          const renderer::RenderedFrame& rendered) {
    std::vector<int64_t> pixels(65536, 0);
    for (int y = 0; y < rendered.instance_ids.rows; ++y) {
        const uint16_t* row = rendered.instance_ids.ptr<uint16_t>(y);
        for (int x = 0; x < rendered.instance_ids.cols; ++x) ++pixels[row[x]];
    }
    std::vector<double> out;
    size_t silhouette = 0;
    for (const scene::Instance& inst : frame.instances) {
        if (!scene::Annotated(inst.category)) continue;
        const renderer::Silhouette& s = rendered.silhouettes[silhouette++];
        BERRYSYNTH_CHECK(s.instance_id == inst.instance_id);
        if (inst.category != scene::Category::kFruit) continue;
        // The silhouette's count stands in for the amodal area here: what occlusion targets were
        // tuned on, and it differs from the written visib_fract only at rare edge pixels.
        const int64_t visible = pixels[inst.instance_id];
        out.push_back(VisibleFraction(visible, std::max(s.pixel_count, visible)));
    }
    return out;
}

FrameRecord Annotate(const scene::FrameDescription& frame, const renderer::RenderedFrame& rendered) {
    FrameRecord record;
    ImageRecord& im = record.image;
    const std::string stem = FrameStem(frame.frame_index);
    im.id = frame.frame_index + 1;
    im.file_name = "rgb/" + stem + ".png";
    im.depth_file_name = "depth/" + stem + ".png";
    im.instances_file_name = "instances/" + stem + ".png";
    im.width = frame.camera.width;
    im.height = frame.camera.height;
    im.depth_unit_m = kDepthUnitM;
    im.depth_model = !frame.stereo_depth ? "ideal" : frame.stereo_depth->active ? "active_stereo" : "realsense_stereo";
    im.frame_index = frame.frame_index;
    im.seed = frame.seed;
    im.draws = frame.draws;
    im.camera = frame.camera;
    im.world_from_camera = RowMajor(frame.world_from_camera);
    if (frame.stereo_depth) {
        im.depth_alignment = scene::DepthAlignmentName(frame.stereo_depth->alignment);
        if (frame.stereo_depth->alignment == scene::DepthAlignment::kDepth) {
            im.depth_camera = frame.stereo_depth->stream;
            im.color_from_depth = RowMajor(frame.stereo_depth->camera.ColorFromDepth());
        }
    }

    const Eigen::Isometry3d camera_from_world = frame.world_from_camera.inverse();
    std::unordered_map<uint16_t, Rle> masks = EncodeLabels(rendered.instance_ids);
    // images[].instances: every id the map holds, ascending.
    for (const scene::Instance& inst : frame.instances) {
        if (!masks.contains(inst.instance_id)) continue;
        im.instances.push_back({inst.instance_id, static_cast<int>(inst.category), inst.fruit_instance_id});
    }
    std::sort(im.instances.begin(), im.instances.end(),
              [](const InstanceRecord& a, const InstanceRecord& b) { return a.instance_id < b.instance_id; });
    // A fruit's own parts: its peduncle (fruit instance id -> the peduncle's), and back.
    std::unordered_map<uint16_t, uint16_t> peduncle_of;
    for (const scene::Instance& inst : frame.instances) {
        if (inst.category == scene::Category::kPeduncle) peduncle_of[inst.fruit_instance_id] = inst.instance_id;
    }
    std::unordered_map<uint16_t, int64_t> annotation_of;  // fruit instance id -> its annotation id
    size_t annotated = 0;
    for (size_t k = 0; k < frame.instances.size(); ++k) {
        const scene::Instance& inst = frame.instances[k];
        if (!scene::Annotated(inst.category)) continue;
        const std::vector<renderer::KeypointHit>& hits = rendered.keypoint_hits[annotated];
        const renderer::Silhouette& s = rendered.silhouettes[annotated++];
        BERRYSYNTH_CHECK(s.instance_id == inst.instance_id);
        const auto mask = masks.find(inst.instance_id);
        if (mask == masks.end()) continue;  // COCO has no empty masks: a hidden instance gets no label
        AnnotationRecord a;
        a.segmentation = std::move(mask->second);
        a.area = a.segmentation.Area();
        a.id = frame.frame_index * kAnnotationIdStride + static_cast<int64_t>(k) + 1;
        a.image_id = im.id;
        a.category_id = static_cast<int>(inst.category);
        a.instance_id = inst.instance_id;
        const cv::Rect box = *a.segmentation.Bbox();
        a.bbox = {box.x, box.y, box.width, box.height};
        // The visible mask lies inside the silhouette, up to the rare pixel where the ray cast
        // of the whole scene and of the instance alone round differently at an edge: the amodal
        // mask is their union, so that area <= area_amodal always.
        const cv::Rect amodal = s.pixel_count > 0 ? (s.bbox | box) : box;
        a.bbox_amodal = {amodal.x, amodal.y, amodal.width, amodal.height};
        a.area_amodal = AmodalArea(rendered.instance_ids, inst.instance_id, box, s);
        a.visib_fract = VisibleFraction(a.area, a.area_amodal);

        // Keypoints in the camera frame; a fruit's own part is its peduncle, a peduncle's its fruit.
        const Eigen::Isometry3d camera_from_object = camera_from_world * inst.world_from_object;
        std::vector<Eigen::Vector3d> points;
        for (const Eigen::Vector3f& p : scene::ModelKeypoints(inst)) points.push_back(camera_from_object * p.cast<double>());
        const bool fruit = inst.category == scene::Category::kFruit;
        BERRYSYNTH_CHECK(points.size() == (fruit ? 2u : 3u));
        const auto peduncle = peduncle_of.find(inst.instance_id);
        const uint16_t own_part = fruit ? (peduncle == peduncle_of.end() ? 0 : peduncle->second) : inst.fruit_instance_id;
        for (size_t i = 0; i < points.size(); ++i) {
            a.keypoints.push_back(MakeKeypoint(im, points[i], SeenFirst(hits[i], inst.instance_id, own_part)));
        }
        if (fruit) {
            a.fruit = FruitLabelOf(frame, inst, camera_from_object, points[0], points[1]);
            annotation_of[inst.instance_id] = a.id;
        } else {
            PeduncleLabel p;
            // Fruit come before their peduncles: its annotation, if it has one, is made.
            const auto of = annotation_of.find(inst.fruit_instance_id);
            p.fruit_annotation_id = of == annotation_of.end() ? 0 : of->second;
            p.picking_offset_m = inst.picking_offset_m;
            p.peduncle_axis = ToArray((points[2] - points[0]).normalized());
            p.calyx_cam = ToArray(points[0]);
            p.picking_point_cam = ToArray(points[1]);
            a.peduncle = p;
        }
        record.annotations.push_back(std::move(a));
    }
    return record;
}

}  // namespace berrysynth::exporters
