#include "scene/asset_library.h"

#include <Eigen/Geometry>

#include "scene/mesh_loader.h"

namespace berrysynth::scene {
namespace {

Mesh GroundQuad(const BackgroundSpec& bg) {
    const float h = static_cast<float>(bg.ground_size_m / 2);
    Mesh m;
    m.positions = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
    m.normals.assign(4, Eigen::Vector3f::UnitZ());
    m.colors.assign(4, *bg.ground_color);
    m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    m.material.roughness = 0.9f;
    return m;
}

}  // namespace

Asset MakeFruitAsset(Mesh mesh, const Eigen::Vector3f& stem, const Eigen::Vector3f& tip,
                     std::string name) {
    const Eigen::Quaternionf to_model = Eigen::Quaternionf::FromTwoVectors(tip - stem, Eigen::Vector3f::UnitZ());
    for (Eigen::Vector3f& p : mesh.positions) p = to_model * p;
    for (Eigen::Vector3f& n : mesh.normals) n = to_model * n;
    const Eigen::Vector3f centre = ComputeBounds(mesh).Centre();
    for (Eigen::Vector3f& p : mesh.positions) p -= centre;

    Asset a;
    a.name = std::move(name);
    a.axis = FruitAxis{to_model * stem - centre, to_model * tip - centre};
    a.fruit.length_m = (tip - stem).norm();
    const Eigen::Vector3f size = ComputeBounds(mesh).Size();
    a.fruit.width_m = std::max(size.x(), size.y());
    a.mesh = std::move(mesh);
    return a;
}

AssetLibrary::AssetLibrary(const SceneSpec& spec) {
    // One load per distinct (file, scale, axis): demo specs repeat a mesh many times.
    std::map<std::string, std::shared_ptr<const Asset>> loaded;
    uint32_t next_id = 1;
    for (const FruitSpec& f : spec.fruit) {
        const std::string key = f.mesh.string() + "|" + std::to_string(f.scale) + "|" +
                                std::to_string(f.stem.x()) + "," + std::to_string(f.stem.y()) + "," + std::to_string(f.stem.z()) + "|" +
                                std::to_string(f.tip.x()) + "," + std::to_string(f.tip.y()) + "," + std::to_string(f.tip.z());
        auto& slot = loaded[key];
        if (!slot) {
            Mesh mesh = LoadMesh(f.mesh, f.loc);
            const float s = static_cast<float>(f.scale);
            for (Eigen::Vector3f& p : mesh.positions) p *= s;
            Asset a = MakeFruitAsset(std::move(mesh), f.stem.cast<float>() * s, f.tip.cast<float>() * s, f.mesh_as_written);
            a.id = next_id++;
            slot = std::make_shared<const Asset>(std::move(a));
        }
        fruit_.push_back(slot);
    }
    if (spec.background.ground_color) {
        Asset g;
        g.id = next_id++;
        g.name = "ground";
        g.mesh = GroundQuad(spec.background);
        ground_ = std::make_shared<const Asset>(std::move(g));
    }
}

}  // namespace berrysynth::scene
