// Plant meshes (foliage[].mesh) and scene meshes (scene_meshes) through the real binary: their
// instances and categories in the dataset, occlusion and shadows, fruit hung at given truss points.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/test_paths.h"
#include "tests/tools/cli.h"

namespace berrysynth::testing {
namespace {

namespace fs = std::filesystem;

// An OBJ object `name`: the box [lo, hi], faces wound outward.
std::string ObjBox(const std::string& name, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int first_vertex) {
    std::string obj = "o " + name + "\n";
    for (int i = 0; i < 8; ++i) {
        obj += "v " + std::to_string(i & 1 ? hi.x() : lo.x()) + " " + std::to_string(i & 2 ? hi.y() : lo.y()) + " " +
               std::to_string(i & 4 ? hi.z() : lo.z()) + "\n";
    }
    static const int kFaces[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                                      {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
    for (const auto& f : kFaces) {
        obj += "f " + std::to_string(first_vertex + f[0]) + " " + std::to_string(first_vertex + f[1]) + " " +
               std::to_string(first_vertex + f[2]) + "\n";
    }
    return obj;
}

// A camera 1 m above the origin looking down (image right = world +x, image down = world -y),
// dim ambient light and a directional light that travels +x and down at 45 degrees.
constexpr const char* kTopView = R"(seed: 3
frames: 1
camera:
  intrinsics: {width: 160, height: 120, fx: 150, fy: 150}
  look_at: {eye: [0, 0, 1], target: [0, 0, 0], up: [0, 1, 0]}
ambient: {intensity: 0.3}
lights:
  - {type: directional, direction: [1, 0, -1], intensity: 3}
)";

nlohmann::json Render(const fs::path& dir, const std::string& name, const std::string& spec) {
    Spit(dir / (name + ".yaml"), spec);
    const fs::path out = dir / name;
    const CommandResult r = RunBerrysynth("render '" + (dir / (name + ".yaml")).string() + "' -o '" + out.string() + "' -q");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(Slurp(out / "annotations.json"));
}

// How many instances of each category the frame's images[].instances lists.
std::map<int, int> CategoryCounts(const nlohmann::json& coco) {
    std::map<int, int> counts;
    for (const nlohmann::json& i : coco["images"][0]["instances"]) ++counts[i["category_id"].get<int>()];
    return counts;
}

TEST(SceneMeshesCliTest, ANodeOfAFileIsAnInstanceOfItsCategory) {
    const fs::path dir = ScratchDir();
    // Two nodes: a gutter along y and a substrate bag on it, both in view.
    Spit(dir / "row.obj", ObjBox("gutter", {-0.3, -0.05, 0}, {-0.1, 0.05, 0.05}, 1) +
                              ObjBox("bag", {0.1, -0.05, 0}, {0.3, 0.05, 0.08}, 9));
    const std::string fruit = "fruit:\n  - {procedural: {shape: conical, peduncle: false}, position: [0, 0.2, 0.1]}\n";
    const nlohmann::json separate = Render(dir, "separate", std::string(kTopView) + fruit +
                                                                "scene_meshes:\n  - {mesh: row.obj, nodes: separate, category: ground}\n");
    EXPECT_EQ(CategoryCounts(separate), (std::map<int, int>{{1, 1}, {5, 2}}));
    const nlohmann::json merged = Render(dir, "merged", std::string(kTopView) + fruit + "scene_meshes:\n  - {mesh: row.obj}\n");
    EXPECT_EQ(CategoryCounts(merged), (std::map<int, int>{{1, 1}, {6, 1}}));
    // Each of the two nodes covers its own side of the instance map.
    const cv::Mat ids = cv::imread((dir / "separate" / "instances" / "000000.png").string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(ids.empty());
    const int left = ids.at<uint16_t>(60, 80 - 30), right = ids.at<uint16_t>(60, 80 + 30);  // x = -0.2 and +0.2 at ~0.95 m
    EXPECT_NE(left, 0);
    EXPECT_NE(right, 0);
    EXPECT_NE(left, right);
    // Its ids are those that images[].instances lists with category 5.
    for (const nlohmann::json& i : separate["images"][0]["instances"]) {
        if (i["instance_id"] == left || i["instance_id"] == right) EXPECT_EQ(i["category_id"], 5);
    }
}

TEST(SceneMeshesCliTest, ATableTopHidesTheFruitUnderIt) {
    const fs::path dir = ScratchDir();
    // A table top over the half x < 0 of the berry, 20 cm above it.
    Spit(dir / "table.obj", ObjBox("top", {-0.2, -0.2, 0.3}, {0, 0.2, 0.32}, 1));
    const std::string fruit =
        "fruit:\n  - {procedural: {shape: globose, width_m: 0.04, peduncle: false}, position: [0, 0, 0.1], direction: [1, 0, 0]}\n";
    const nlohmann::json open = Render(dir, "open", std::string(kTopView) + fruit);
    const nlohmann::json covered = Render(dir, "covered", std::string(kTopView) + fruit + "scene_meshes:\n  - {mesh: table.obj}\n");
    ASSERT_EQ(open["annotations"].size(), 1u);
    ASSERT_EQ(covered["annotations"].size(), 1u);
    EXPECT_DOUBLE_EQ(open["annotations"][0]["visib_fract"].get<double>(), 1.0);
    const double visible = covered["annotations"][0]["visib_fract"].get<double>();
    EXPECT_GT(visible, 0.3);
    EXPECT_LT(visible, 0.7);
}

TEST(SceneMeshesCliTest, ASceneMeshCastsAShadowOnTheGround) {
    const fs::path dir = ScratchDir();
    // A board at z 0.2 over x in [-0.2, 0]: the light, travelling +x and down at 45 degrees,
    // throws its shadow on the ground at x in [0, 0.2], which the camera sees right of centre.
    Spit(dir / "board.obj", ObjBox("board", {-0.2, -0.1, 0.2}, {0, 0.1, 0.21}, 1));
    const std::string spec = std::string(kTopView) + "background: {ground: {color: [0.5, 0.5, 0.5]}}\n" +
                             "fruit:\n  - {procedural: {shape: conical, peduncle: false}, position: [0.1, 0.3, 0.05]}\n";
    Render(dir, "bare", spec);
    Render(dir, "board", spec + "scene_meshes:\n  - {mesh: board.obj}\n");
    const cv::Mat bare = cv::imread((dir / "bare" / "rgb" / "000000.png").string());
    const cv::Mat board = cv::imread((dir / "board" / "rgb" / "000000.png").string());
    ASSERT_FALSE(bare.empty());
    ASSERT_FALSE(board.empty());
    const cv::Vec3b lit = bare.at<cv::Vec3b>(60, 95), shaded = board.at<cv::Vec3b>(60, 95);  // ground at x = 0.1
    EXPECT_LT(shaded[1] + 30, lit[1]) << "lit " << lit << ", under the board's shadow " << shaded;
}

TEST(SceneMeshesCliTest, FruitHangAtAMeshPlantsTrussPoints) {
    const fs::path dir = ScratchDir();
    // A "plant": a crown box and a stem towards a truss point 12 cm out at 15 cm (4 cm beyond the
    // stem: the berry hangs clear of it), Y-up as exported.
    Spit(dir / "plant.obj", ObjBox("crown", {-0.03, 0, -0.03}, {0.03, 0.05, 0.03}, 1) +
                                ObjBox("stem", {0.03, 0.14, -0.005}, {0.08, 0.15, 0.005}, 9));
    const nlohmann::json coco = Render(dir, "plant", std::string(kTopView) +
                                                         "foliage:\n  - {mesh: plant.obj, up_axis: y, position: [0, 0, 0], yaw_deg: 90,"
                                                         " truss_points: [[0.12, 0.15, 0]]}\n"
                                                         "fruit:\n  - {procedural: {shape: conical, width_m: 0.02, peduncle: false}, position: on_plants}\n");
    EXPECT_EQ(CategoryCounts(coco), (std::map<int, int>{{1, 1}, {2, 1}}));
    ASSERT_EQ(coco["annotations"].size(), 1u);
    // The stem keypoint (a berry without a stalk hangs by its calyx) is the truss point: (0.12,
    // 0, 0.15) after up_axis y, at (0, 0.12, 0.15) after the 90-degree yaw.
    const nlohmann::json& a = coco["annotations"][0];
    Eigen::Matrix4d world_from_camera;
    for (int k = 0; k < 16; ++k) world_from_camera(k / 4, k % 4) = coco["images"][0]["world_from_camera"][k].get<double>();
    const Eigen::Vector4d stem_cam(a["stem_cam"][0].get<double>(), a["stem_cam"][1].get<double>(), a["stem_cam"][2].get<double>(), 1);
    const Eigen::Vector3d stem = (world_from_camera * stem_cam).head<3>();
    EXPECT_LT((stem - Eigen::Vector3d(0, 0.12, 0.15)).norm(), 1e-3) << stem.transpose();
}

}  // namespace
}  // namespace berrysynth::testing
