#include "exporters/bop_writer.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "exporters/coco_json.h"
#include "scene/error.h"
#include "scene/mesh_loader.h"
#include "tests/test_paths.h"
#include "tools/pipeline/render_job.h"

namespace berrysynth::exporters {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using testing::Slurp;

Json LoadJson(const fs::path& p) { return Json::parse(Slurp(p)); }

// Two procedural berries, one half hiding the other, and a mesh berry cut by the image's
// right edge: occlusion, truncation, and models both shared and unique per instance.
fs::path WriteSpec(const fs::path& dir) {
    const std::string mesh = (testing::SourceDir() / "assets/strawberry/conical_01.ply").string();
    const fs::path spec = dir / "bop.yaml";
    std::ofstream(spec) << "seed: 7\nframes: 3\n"
                           "camera:\n"
                           "  intrinsics: {width: 320, height: 240, fx: 300, fy: 300, cx: 159.5, cy: 119.5}\n"
                           "  look_at: {eye: [0, -0.3, 0.1], target: [0, 0, 0.1]}\n"
                           "background: {color: [0.5, 0.6, 0.7]}\n"
                           "lights: [{type: directional, direction: [0.3, 0.5, -1], intensity: 3}]\n"
                           "fruit:\n"
                           "  - {procedural: {shape: conical}, position: [0, 0, 0.1], orientation: uniform}\n"
                           "  - {procedural: {shape: globose}, position: [0.012, -0.07, 0.1], orientation: uniform}\n"
                           "  - {mesh: '" + mesh + "', stem: [0, 0, 0], tip: [0, 0, -0.0319], position: [0.165, 0, 0.1],\n"
                           "     orientation: uniform}\n";
    return spec;
}

void Render(const fs::path& spec, const fs::path& out, OutputMode mode = OutputMode::kNew) {
    pipeline::RenderOptions o;
    o.spec = spec;
    o.out = out;
    o.threads = 2;
    o.bop = true;
    o.quiet = true;
    o.mode = mode;
    pipeline::RunRender(o);
}

TEST(BopWriterTest, SceneFoldersHoldAThousandFrames) {
    EXPECT_EQ(BopImageOf(0), (BopImageId{0, 0}));
    EXPECT_EQ(BopImageOf(999), (BopImageId{0, 999}));
    EXPECT_EQ(BopImageOf(1000), (BopImageId{1, 0}));
    EXPECT_EQ(BopImageOf(123456), (BopImageId{123, 456}));
    EXPECT_EQ(BopSceneDir(1), fs::path("bop/train_pbr/000001"));
}

TEST(BopWriterTest, RefusesADistortedCamera) {
    scene::CameraIntrinsics k;
    EXPECT_NO_THROW(CheckBopCamera(k));
    k.distortion = scene::DistortionModel::kInverseBrownConrady;
    EXPECT_NO_THROW(CheckBopCamera(k));  // zero coefficients: a pinhole after all
    k.coeffs[0] = 0.1;
    try {
        CheckBopCamera(k);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), Error::Kind::kBadInput);
        EXPECT_NE(std::string(e.what()).find("BOP's pinhole cam_K"), std::string::npos) << e.what();
    }
}

TEST(BopWriterTest, ExportAgreesWithTheCocoFiles) {
    const fs::path scratch = testing::ScratchDir();
    const fs::path out = scratch / "out";
    Render(WriteSpec(scratch), out);
    const Dataset coco = ReadDataset(out);
    const fs::path bop = out / "bop";
    const fs::path scene = out / BopSceneDir(0);
    const Json camera = LoadJson(bop / "camera.json");
    const Json scene_camera = LoadJson(scene / "scene_camera.json");
    const Json scene_gt = LoadJson(scene / "scene_gt.json");
    const Json gt_info = LoadJson(scene / "scene_gt_info.json");
    const Json gt_coco = LoadJson(scene / "scene_gt_coco.json");
    const Json models_info = LoadJson(bop / "models" / "models_info.json");
    EXPECT_EQ(camera["fx"], 300.0);
    EXPECT_EQ(camera["width"], 320);

    ASSERT_EQ(coco.frames.size(), 3u);
    size_t fruit = 0;
    bool occluded = false, truncated = false;
    for (const FrameRecord& f : coco.frames) {
        const std::string im = std::to_string(BopImageOf(f.image.frame_index).im_id);
        const std::string stem = FrameStem(BopImageOf(f.image.frame_index).im_id);
        const Json& cam = scene_camera[im];
        const scene::CameraIntrinsics& k = f.image.camera;
        EXPECT_EQ(cam["cam_K"], Json({k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0}));
        const double depth_scale = cam["depth_scale"];
        EXPECT_DOUBLE_EQ(depth_scale, f.image.depth_unit_m * 1000.0);

        // BOP depth * depth_scale is the COCO depth in millimetres.
        const cv::Mat coco_depth = cv::imread((out / f.image.depth_file_name).string(), cv::IMREAD_UNCHANGED);
        const cv::Mat bop_depth = cv::imread((scene / "depth" / (stem + ".png")).string(), cv::IMREAD_UNCHANGED);
        ASSERT_EQ(bop_depth.type(), CV_16UC1);
        cv::Mat coco_mm, bop_mm;
        coco_depth.convertTo(coco_mm, CV_64F, f.image.depth_unit_m * 1000.0);
        bop_depth.convertTo(bop_mm, CV_64F, depth_scale);
        EXPECT_EQ(cv::norm(coco_mm, bop_mm, cv::NORM_INF), 0.0);
        EXPECT_EQ(Slurp(out / f.image.file_name), Slurp(scene / "rgb" / (stem + ".png")));

        // BOP objects are the fruit annotations, in order (peduncles are COCO's alone).
        std::vector<const AnnotationRecord*> fruit_annotations;
        for (const AnnotationRecord& a : f.annotations) {
            if (a.fruit) fruit_annotations.push_back(&a);
        }
        const Json& gts = scene_gt[im];
        const Json& infos = gt_info[im];
        ASSERT_EQ(gts.size(), fruit_annotations.size());
        ASSERT_EQ(infos.size(), fruit_annotations.size());
        for (size_t g = 0; g < fruit_annotations.size(); ++g) {
            const AnnotationRecord& a = *fruit_annotations[g];
            ++fruit;
            const std::vector<double> r = gts[g]["cam_R_m2c"];
            for (int i = 0; i < 3; ++i) EXPECT_NEAR(r[3 * i + 2], a.fruit->stem_to_tip[i], 1e-6) << a.id;
            const std::vector<double> t = gts[g]["cam_t_m2c"];
            for (int i = 0; i < 3; ++i) EXPECT_NEAR(t[i], a.fruit->cam_t_m2c[i], 1e-9);
            EXPECT_EQ(models_info[std::to_string(gts[g]["obj_id"].get<int>())]["asset"], a.fruit->asset);

            const std::string mask_name = stem + "_" + FrameStem(static_cast<int64_t>(g)) + ".png";
            const cv::Mat visib = cv::imread((scene / "mask_visib" / mask_name).string(), cv::IMREAD_UNCHANGED);
            const cv::Mat all = cv::imread((scene / "mask" / mask_name).string(), cv::IMREAD_UNCHANGED);
            ASSERT_EQ(visib.type(), CV_8UC1);
            ASSERT_EQ(all.type(), CV_8UC1);
            EXPECT_EQ(cv::countNonZero(visib != Decode(a.segmentation) * 255), 0) << mask_name;
            EXPECT_EQ(cv::countNonZero(visib & ~all), 0) << mask_name << ": visible pixels outside the silhouette";
            const Json& info = infos[g];
            EXPECT_EQ(info["px_count_visib"], a.area);
            EXPECT_EQ(info["px_count_all"], cv::countNonZero(all));
            EXPECT_LE(info["px_count_valid"].get<int>(), info["px_count_all"].get<int>());
            EXPECT_EQ(info["bbox_visib"], Json({a.bbox[0], a.bbox[1], a.bbox[2] - 1, a.bbox[3] - 1}));
            occluded |= info["px_count_visib"] < info["px_count_all"] && a.bbox[0] + a.bbox[2] < f.image.width;
            truncated |= a.bbox[0] + a.bbox[2] == f.image.width;
        }
    }
    EXPECT_TRUE(occluded) << "the spec should hide part of a berry";
    EXPECT_TRUE(truncated) << "the spec should cut a berry at the image edge";
    EXPECT_EQ(gt_coco["annotations"].size(), fruit);

    // Two procedural berries per frame, unique per instance, plus one shared mesh.
    ASSERT_EQ(models_info.size(), 2u * coco.frames.size() + 1);
    for (const auto& [obj, info] : models_info.items()) {
        const fs::path ply = bop / "models" / ("obj_" + FrameStem(std::stoi(obj)) + ".ply");
        const scene::Mesh mesh = scene::LoadMesh(ply, FileLoc{ply.string()}).mesh;
        const scene::Bounds b = scene::ComputeBounds(mesh);
        const Eigen::Vector3d size = b.Size().cast<double>();
        EXPECT_NEAR(b.min.x(), info["min_x"].get<double>(), 1e-3) << obj;
        EXPECT_NEAR(b.min.y(), info["min_y"].get<double>(), 1e-3) << obj;
        EXPECT_NEAR(b.min.z(), info["min_z"].get<double>(), 1e-3) << obj;
        EXPECT_NEAR(size.x(), info["size_x"].get<double>(), 1e-3) << obj;
        EXPECT_NEAR(size.y(), info["size_y"].get<double>(), 1e-3) << obj;
        EXPECT_NEAR(size.z(), info["size_z"].get<double>(), 1e-3) << obj;
        // Millimetres, centred on the box, stem-to-tip along +Z: a berry is longest along its axis
        // or nearly so, and tens of millimetres long.
        EXPECT_NEAR(b.Centre().norm(), 0.0, 1e-3) << obj;
        EXPECT_GT(size.z(), 10.0) << obj;
        const double diameter = info["diameter"];
        EXPECT_GE(diameter, size.maxCoeff() - 1e-6) << obj;
        EXPECT_LE(diameter, size.norm() + 1e-6) << obj;
        EXPECT_EQ(info["symmetries_continuous"][0]["axis"], Json({0, 0, 1})) << obj;
    }
}

TEST(BopWriterTest, ResumedRunEqualsOneRun) {
    const fs::path scratch = testing::ScratchDir();
    const fs::path spec = WriteSpec(scratch);
    Render(spec, scratch / "one");
    const fs::path two = scratch / "two";
    Render(spec, two);
    // What a kill after frame 0 leaves: frames 1 and 2 uncommitted, half-written files, no
    // joined files.
    for (const char* f : {".berrysynth/frames/000001.json", ".berrysynth/frames/000002.json", "annotations.json",
                          "bop/train_pbr/000000/scene_gt.json", "bop/models/models_info.json", "bop/models/obj_000002.ply"}) {
        ASSERT_TRUE(fs::remove(two / f)) << f;
    }
    std::ofstream(two / "bop/train_pbr/000000/mask/000001_000000.png") << "garbage";
    std::ofstream(two / "bop/train_pbr/000000/mask/000002_000000.png.tmp") << "half";
    Render(spec, two, OutputMode::kResume);
    size_t files = 0;
    for (const auto& entry : fs::recursive_directory_iterator(scratch / "one" / "bop")) {
        if (!entry.is_regular_file()) continue;
        const fs::path rel = fs::relative(entry.path(), scratch / "one");
        EXPECT_EQ(Slurp(entry.path()), Slurp(two / rel)) << rel;
        ++files;
    }
    EXPECT_GT(files, 20u);
    EXPECT_FALSE(fs::exists(two / "bop/train_pbr/000000/mask/000002_000000.png.tmp"));
}

}  // namespace
}  // namespace berrysynth::exporters
