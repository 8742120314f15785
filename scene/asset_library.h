// Meshes loaded once per spec, moved into their model frame, shared by every frame.
#pragma once

#include <Eigen/Core>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scene/mesh.h"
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
    std::vector<std::pair<std::string, std::string>> labels;  // e.g. shape, ripeness
};

struct Asset {
    uint32_t id = 0;     // unique within the library: the renderer's cache key
    std::string name;    // "assets/strawberry/x.obj" or "procedural:<hash>"
    Mesh mesh;           // model frame: origin at the bbox centre, +Z along stem-to-tip (fruit)
    std::optional<FruitAxis> axis;
    FruitInfo fruit;
};

class AssetLibrary {
public:
    // Loads every mesh the spec names; throws Error at the spec location of a bad mesh.
    explicit AssetLibrary(const SceneSpec& spec);

    std::shared_ptr<const Asset> Fruit(size_t fruit_index) const { return fruit_[fruit_index]; }
    std::shared_ptr<const Asset> Ground() const { return ground_; }

private:
    std::vector<std::shared_ptr<const Asset>> fruit_;
    std::shared_ptr<const Asset> ground_;
};

// Moves a fruit mesh into its model frame (origin at the bbox centre, +Z = stem to tip).
Asset MakeFruitAsset(Mesh mesh, const Eigen::Vector3f& stem, const Eigen::Vector3f& tip,
                     std::string name);

}  // namespace berrysynth::scene
