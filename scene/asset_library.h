// Meshes as the renderer and the labels see them: mesh files loaded once per spec, procedural
// berries generated per instance (cached by parameters), each moved into its model frame.
#pragma once

#include <Eigen/Geometry>
#include <atomic>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "scene/mesh.h"
#include "scene/occupancy_grid.h"
#include "scene/procedural/foliage.h"
#include "scene/procedural/strawberry.h"
#include "scene/spec/scene_spec.h"

namespace berrysynth::scene {

struct FruitAxis {
    Eigen::Vector3f stem;  // model frame, metres
    Eigen::Vector3f tip;
};

// Measured or generated properties of a fruit, recorded in annotations (DATASET.md `fruit`).
struct FruitInfo {
    double length_m = 0;  // |tip - stem|
    double width_m = 0;   // largest extent perpendicular to the axis
    std::vector<std::pair<std::string, std::string>> labels;  // shape, ripeness, ...
    std::vector<std::pair<std::string, double>> numbers;      // drawn generator parameters
};

struct Asset {
    uint32_t id = 0;     // unique for the process: the renderer's cache key
    std::string name;    // "assets/strawberry/x.ply" or "procedural:<parameter hash>"
    Mesh mesh;           // model frame: origin at the bbox centre, +Z along stem-to-tip (fruit)
    std::optional<FruitAxis> axis;
    // A peduncle: its axis, from where it leaves the calyx to its far end (model frame, points
    // equally spaced in arc length).
    std::vector<Eigen::Vector3f> centreline;
    FruitInfo fruit;
    std::vector<Sphere> extent;  // model frame: CoveringSpheres(mesh), the placement test's shape
};

// A procedural berry: the fruit (berry and calyx) and its peduncle, in the same model frame.
struct ProceduralFruit {
    std::shared_ptr<const Asset> fruit;
    std::shared_ptr<const Asset> peduncle;  // null when the berry has none
};

// A procedural plant: its leaves and trusses (one instance, category plant) and the space they
// fill.
struct PlantAsset {
    std::shared_ptr<const Asset> mesh;
    std::shared_ptr<const OccupancyGrid> occupied;  // plant frame: the leaves
    std::vector<Eigen::Vector3f> truss_points;      // plant frame: Plant::truss_points
};

// A scene_meshes entry's instance (one per node with `nodes: separate`): placed once, the same
// in every frame, and, as plants are, kept out of by fruit.
struct SceneMeshAsset {
    std::shared_ptr<const Asset> mesh;  // named "FILE" or "FILE#NODE"; mesh frame, metres
    std::shared_ptr<const OccupancyGrid> occupied;  // mesh frame
    Eigen::Isometry3d world_from_mesh = Eigen::Isometry3d::Identity();
    Category category = Category::kOther;
};

uint32_t NextAssetId();

// Flowers made per spec, each of a size and cupping of its own (scene/procedural/flower.h).
inline constexpr int kFlowerVariants = 6;

// The fruit model frame of a mesh: origin at the bbox centre of the mesh turned so that
// stem-to-tip is +Z (DATASET.md).
Eigen::Isometry3f FruitModelFromMesh(const Mesh& mesh, const Eigen::Vector3f& stem, const Eigen::Vector3f& tip);
Asset MakeFruitAsset(Mesh mesh, const Eigen::Vector3f& stem, const Eigen::Vector3f& tip, std::string name);

class AssetLibrary {
public:
    // Loads every mesh the spec names; throws Error at the spec location of a bad mesh.
    explicit AssetLibrary(const SceneSpec& spec);

    // The assets of fruit group `group`'s meshes, in FruitSpec::meshes' order (none for a
    // procedural group).
    const std::vector<std::shared_ptr<const Asset>>& MeshFruit(size_t group) const {
        return mesh_fruit_[group];
    }
    // Generates (or finds in a small cache) the berry with these parameters. Thread-safe.
    ProceduralFruit Procedural(const StrawberryParams& params) const;
    // The same for a plant.
    PlantAsset Plant(const PlantParams& params) const;
    // Foliage group `group`'s mesh plant (foliage[].mesh), loaded once; the group must have one.
    const PlantAsset& MeshPlant(size_t group) const { return *mesh_plants_[group]; }
    // Every scene_meshes entry's instances, in the spec's order (a file's nodes in its order).
    const std::vector<SceneMeshAsset>& SceneMeshes() const { return scene_meshes_; }
    // kFlowerVariants flowers (category 4) when a foliage group can draw flowers, else none.
    const std::vector<std::shared_ptr<const Asset>>& Flowers() const { return flowers_; }
    // The ground plane of each surface the spec's frames can draw (none without a plane).
    const std::vector<std::pair<GroundKind, std::shared_ptr<const Asset>>>& Grounds() const {
        return grounds_;
    }

private:
    // Most recently used first; sized so that a run's variants stay resident.
    template <typename T>
    struct Cache {
        size_t capacity;
        std::list<std::pair<uint64_t, T>> entries;
        std::optional<T> Find(uint64_t hash);
        void Add(uint64_t hash, T value);
    };

    std::vector<std::vector<std::shared_ptr<const Asset>>> mesh_fruit_;
    std::vector<std::pair<GroundKind, std::shared_ptr<const Asset>>> grounds_;
    std::vector<std::shared_ptr<const Asset>> flowers_;
    std::vector<std::optional<PlantAsset>> mesh_plants_;  // by foliage group; set for mesh groups
    std::vector<SceneMeshAsset> scene_meshes_;
    mutable std::mutex mutex_;
    mutable Cache<ProceduralFruit> berries_;
    mutable Cache<PlantAsset> plants_;
};

}  // namespace berrysynth::scene
