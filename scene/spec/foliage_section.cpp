// `foliage`: groups of procedural strawberry plants, or of a plant mesh file (foliage[].mesh).
#include "scene/spec/spec_sections.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string_view>

#include "scene/procedural/foliage.h"

namespace berrysynth::scene {
namespace {

// The keys a mesh plant (foliage[].mesh) takes; the others shape a generated plant.
constexpr std::string_view kMeshPlantKeys[] = {"count", "position", "yaw_deg", "flowers", "roughness", "specular",
                                               "mesh", "scale", "up_axis", "truss_points"};

// `mesh` with its scale, up axis and truss points; a generator key beside it is refused, and
// the mesh's keys without it.
void ReadMeshPlant(const SpecReader& r, const SpecMap& m, const YAML::Node& node, FoliageSpec& f) {
    if (!m.Given("mesh")) {
        for (const char* key : {"scale", "up_axis", "truss_points"}) {
            if (m.Given(key)) r.Fail(m.Given(key), std::string("foliage[].") + key + " belongs to a mesh plant; give foliage[].mesh too, or remove it");
        }
        return;
    }
    for (const auto& entry : node) {
        const std::string key = entry.first.as<std::string>();
        if (std::find(std::begin(kMeshPlantKeys), std::end(kMeshPlantKeys), key) == std::end(kMeshPlantKeys)) {
            r.Fail(entry.first, "foliage[]." + key + " shapes a generated plant, and this group's plants are foliage[].mesh; remove one of them");
        }
    }
    f.mesh = ReadMeshFile(r, m);
    if (const YAML::Node points = m.Given("truss_points")) {
        if (!points.IsSequence()) r.Fail(points, "foliage[].truss_points must be a list of [x, y, z] points in the mesh file's coordinates");
        for (const auto& point : points) f.truss_points.push_back(r.Vector3(point, "foliage[].truss_points[]"));
    }
}

FoliageSpec ReadPlantGroup(const SpecReader& r, const YAML::Node& node) {
    const SpecMap m(r, node, "foliage[]");
    FoliageSpec f;
    f.loc = m.Loc();
    ReadMeshPlant(r, m, node, f);
    f.count = m.Distribution("count");
    f.position = m.Vector("position", "a foliage group");
    f.yaw_deg = m.Distribution("yaw_deg");
    f.leaf_count = m.Distribution("leaf_count");
    f.leaflet_length_m = m.Distribution("leaflet_length_m");
    f.lod = m.Distribution("lod");
    f.truss_count = m.Distribution("truss_count");
    f.flowers = m.Distribution("flowers");
    const long points = f.LeastTrussPoints();
    if (std::lround(f.flowers.Highest()) > points) {
        r.Fail(m.Given("flowers"),
               "foliage[].flowers: up to " + std::to_string(std::lround(f.flowers.Highest())) +
                   " flowers on a plant with " + std::to_string(points) + " truss points (" +
                   (f.mesh ? std::string("its truss_points); lower flowers or list more truss_points")
                           : std::to_string(kFruitPerTruss) + " per truss, truss_count at its lowest); lower flowers or raise truss_count"));
    }
    f.min_petiole_length_m = m.Distribution("min_petiole_length_m");
    f.max_petiole_length_m = m.Distribution("max_petiole_length_m");
    if (f.max_petiole_length_m.Lowest() < f.min_petiole_length_m.Highest()) {
        const YAML::Node max = m.Given("max_petiole_length_m");
        r.Fail(max ? max : m.Given("min_petiole_length_m"),
               "foliage[].max_petiole_length_m (the oldest leaf's) can be drawn below "
               "min_petiole_length_m (the youngest leaf's); keep every max at or above every min");
    }
    f.leaf_variation = m.Distribution("leaf_variation");
    f.width_ratio = m.Distribution("width_ratio");
    f.teeth_per_side = m.Distribution("teeth_per_side");
    f.tooth_depth_ratio = m.Distribution("tooth_depth_ratio");
    f.lateral_asymmetry = m.Distribution("lateral_asymmetry");
    f.midrib_fold_deg = m.Distribution("midrib_fold_deg");
    f.droop_rad = m.Distribution("droop_rad");
    f.cupping = m.Distribution("cupping");
    f.color_variation = m.Distribution("color_variation");
    f.yellowing = m.Distribution("yellowing");
    f.senescence = m.Distribution("senescence");
    f.hue_deg = m.Distribution("hue_deg");
    f.value = m.Distribution("value");
    f.stipules = m.Bool("stipules");
    if (m.Given("roughness")) f.roughness = m.Distribution("roughness");
    if (m.Given("specular")) f.specular = m.Distribution("specular");
    f.variants = static_cast<int>(m.Integer("variants"));
    const std::string leaves = m.String("leaves");
    if (leaves != "geometry" && leaves != "cards") {
        r.Fail(m.Given("leaves"), "foliage[].leaves must be geometry or cards");
    }
    f.leaf_cards = leaves == "cards";
    return f;
}

}  // namespace

long FoliageSpec::LeastTrussPoints() const {
    return mesh ? static_cast<long>(truss_points.size()) : kFruitPerTruss * std::lround(truss_count.Lowest());
}

std::vector<FoliageSpec> ReadFoliage(const SpecReader& r, const YAML::Node& list) {
    if (!list.IsSequence()) {
        r.Fail(list, "foliage must be a list of plant groups, each starting with '- '");
    }
    std::vector<FoliageSpec> groups;
    double most = 0;
    for (const auto& node : list) {
        groups.push_back(ReadPlantGroup(r, node));
        most += groups.back().count.Highest();
    }
    if (most > kMaxPlantsPerFrame) {
        r.Fail(list, "up to " + std::to_string(static_cast<int64_t>(most)) +
                         " plants per frame exceed the limit of " +
                         std::to_string(kMaxPlantsPerFrame) +
                         " (kMaxPlantsPerFrame in scene/spec/scene_spec.h; every plant costs "
                         "~15-60k triangles); lower foliage[].count, or raise the limit there "
                         "and rebuild");
    }
    return groups;
}

}  // namespace berrysynth::scene
