// Scene meshes (scene_meshes) and mesh plants (foliage[].mesh) in the frame description: one
// instance per file or per node, posed, scaled and turned up as the spec says, kept out of by
// fruit, and the loader's checks.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "scene/sampler.h"
#include "tests/test_paths.h"

namespace berrysynth::scene {
namespace {

namespace fs = std::filesystem;

// A COLLADA file (Z_UP, metres) of two nodes, "gutter" and "bag", each a triangle of `geometry`
// moved by its node's translation.
constexpr const char* kTwoNodeDae = R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tri" name="tri"><mesh>
      <source id="tri-pos"><float_array id="tri-pos-array" count="9">0 0 0 0.1 0 0 0 0.1 0</float_array>
        <technique_common><accessor source="#tri-pos-array" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="tri-vtx"><input semantic="POSITION" source="#tri-pos"/></vertices>
      <triangles count="1"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 1 2</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene" name="scene">
      <node id="n1" name="gutter"><translate>1 0 0</translate><instance_geometry url="#tri"/></node>
      <node id="n2" name="bag"><translate>0 2 0</translate><instance_geometry url="#tri"/></node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";

constexpr const char* kHead = R"(
seed: 3
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.6, 0.1], target: [0, 0, 0.1]}
fruit:
  - {procedural: {shape: conical, peduncle: false}, position: [0, 0, 0.3]}
)";

SceneSpec SpecIn(const fs::path& dir, const std::string& text) {
    testing::Spit(dir / "row.dae", kTwoNodeDae);
    testing::Spit(dir / "spec.yaml", kHead + text);
    return LoadSceneSpec(dir / "spec.yaml");
}

std::string LoadError(const fs::path& dir, const std::string& text) {
    try {
        const AssetLibrary assets(SpecIn(dir, text));
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(SceneMeshesTest, SeparateNodesAreInstancesOfTheirOwnNamedByTheNode) {
    const fs::path dir = testing::ScratchDir();
    const SceneSpec spec = SpecIn(dir, "scene_meshes:\n  - {mesh: row.dae, nodes: separate, category: plant, position: [0, 0, 0.5]}\n");
    const AssetLibrary assets(spec);
    ASSERT_EQ(assets.SceneMeshes().size(), 2u);
    EXPECT_EQ(assets.SceneMeshes()[0].mesh->name, "row.dae#gutter");
    EXPECT_EQ(assets.SceneMeshes()[1].mesh->name, "row.dae#bag");
    // Each node keeps its own transform and only its own triangle.
    EXPECT_EQ(assets.SceneMeshes()[0].mesh->mesh.TriangleCount(), 1u);
    EXPECT_NEAR(ComputeBounds(assets.SceneMeshes()[0].mesh->mesh).min.x(), 1, 1e-6);
    EXPECT_NEAR(ComputeBounds(assets.SceneMeshes()[1].mesh->mesh).min.y(), 2, 1e-6);
    const FrameDescription f = SampleFrame(spec, assets, 0);
    ASSERT_EQ(f.instances.size(), 3u);  // the fruit, then the two nodes
    for (size_t i = 1; i < 3; ++i) {
        EXPECT_EQ(f.instances[i].category, Category::kPlant);
        EXPECT_EQ(f.instances[i].instance_id, i + 1);
        EXPECT_NEAR(f.instances[i].world_from_object.translation().z(), 0.5, 1e-12);
    }
}

TEST(SceneMeshesTest, AMergedFileIsOneInstanceScaledTurnedAndPosed) {
    const fs::path dir = testing::ScratchDir();
    const SceneSpec spec = SpecIn(dir, "scene_meshes:\n  - {mesh: row.dae, scale: 0.5, up_axis: y, rotation_deg: [0, 0, 90], position: [1, 0, 0]}\n");
    const AssetLibrary assets(spec);
    ASSERT_EQ(assets.SceneMeshes().size(), 1u);
    EXPECT_EQ(assets.SceneMeshes()[0].mesh->name, "row.dae");
    EXPECT_EQ(assets.SceneMeshes()[0].category, Category::kOther);
    // Scaled by 0.5 and +Y turned into +Z: the bag's triangle (y from 2 to 2.1) lies at z 1-1.05.
    const Bounds b = ComputeBounds(assets.SceneMeshes()[0].mesh->mesh);
    EXPECT_NEAR(b.max.z(), 1.05, 1e-6);
    EXPECT_NEAR(b.min.z(), 0, 1e-6);
    // The pose: 90 degrees about Z takes the gutter's +X to +Y, then 1 m along X.
    const Eigen::Isometry3d& pose = assets.SceneMeshes()[0].world_from_mesh;
    EXPECT_LT((pose * Eigen::Vector3d(0.5, 0, 0) - Eigen::Vector3d(1, 0.5, 0)).norm(), 1e-12);
}

TEST(SceneMeshesTest, FruitAreKeptOutOfASceneMesh) {
    const fs::path dir = testing::ScratchDir();
    // A plate 2 cm thick filling x, y in [-0.1, 0.1] at z 0.29-0.31, where fruit may be drawn
    // anywhere in z 0.2-0.4: none of the fruit's spheres may touch it.
    std::string obj;
    for (int i = 0; i < 8; ++i) {
        obj += "v " + std::to_string(i & 1 ? 0.1 : -0.1) + " " + std::to_string(i & 2 ? 0.1 : -0.1) + " " + std::to_string(i & 4 ? 0.31 : 0.29) + "\n";
    }
    obj += "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
    testing::Spit(dir / "plate.obj", obj);
    testing::Spit(dir / "spec.yaml", std::string(kHead).substr(0, std::string(kHead).find("fruit:")) +
                                         "frames: 20\nfruit:\n  - {procedural: {shape: conical, peduncle: false}, position: [0, 0, {uniform: [0.2, 0.4]}]}\n"
                                         "scene_meshes:\n  - {mesh: plate.obj}\n");
    const SceneSpec spec = LoadSceneSpec(dir / "spec.yaml");
    const AssetLibrary assets(spec);
    for (int64_t k = 0; k < 20; ++k) {
        const FrameDescription f = SampleFrame(spec, assets, k);
        const Instance& fruit = f.instances[0];
        for (const Sphere& s : fruit.asset->extent) {
            const double z = (fruit.world_from_object * s.centre.cast<double>()).z();
            EXPECT_TRUE(z + s.radius_m < 0.29 || z - s.radius_m > 0.31) << "frame " << k << ": a sphere at z " << z;
        }
    }
}

TEST(SceneMeshesTest, AMeshPlantHoldsItsTrussPointsAndRefusesGeneratorKeys) {
    const fs::path dir = testing::ScratchDir();
    const SceneSpec spec = SpecIn(dir, "foliage:\n  - {mesh: row.dae, scale: 2, position: [0, 0, 0], truss_points: [[0.1, 0, 0], [0, 0.1, 0]]}\n");
    const AssetLibrary assets(spec);
    const PlantAsset& plant = assets.MeshPlant(0);
    ASSERT_EQ(plant.truss_points.size(), 2u);
    EXPECT_TRUE(plant.truss_points[0].isApprox(Eigen::Vector3f(0.2f, 0, 0)));  // scaled with the mesh
    EXPECT_EQ(plant.mesh->name, "row.dae");
    const FrameDescription f = SampleFrame(spec, assets, 0);
    ASSERT_EQ(f.instances.size(), 2u);
    EXPECT_EQ(f.instances[1].category, Category::kPlant);
    EXPECT_EQ(f.instances[1].asset, plant.mesh);
    EXPECT_NE(LoadError(dir, "foliage:\n  - {mesh: row.dae, position: [0, 0, 0], lod: 0.5}\n")
                  .find("foliage[].lod shapes a generated plant, and this group's plants are foliage[].mesh"),
              std::string::npos);
    EXPECT_NE(LoadError(dir, "foliage:\n  - {position: [0, 0, 0], truss_points: [[0, 0, 0]]}\n")
                  .find("foliage[].truss_points belongs to a mesh plant"),
              std::string::npos);
}

}  // namespace
}  // namespace berrysynth::scene
