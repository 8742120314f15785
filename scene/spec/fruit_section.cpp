// `fruit`: groups of mesh or procedural fruit, their placement and orientation.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <tuple>
#include <utility>

#include "scene/procedural/strawberry.h"
#include "scene/spec/spec_sections.h"

namespace berrysynth::scene {
namespace {

std::string FruitLimit(const std::string& what) {
    return what + " the limit of " + std::to_string(kMaxFruitPerFrame) +
           " fruit per frame (kMaxFruitPerFrame in scene/spec/scene_spec.h; placing fruit "
           "without overlap costs the count squared); lower fruit[].count, or raise the limit "
           "there and rebuild";
}

const std::vector<std::string> kShapeNames = {"conical",   "long_conical", "globose", "cordate",
                                              "biconical", "wedged",       "ovoid",   "oblate"};
const std::vector<std::string> kAcheneInsertionNames = {"sunken", "level", "raised"};
const std::vector<std::string> kSepalAttitudeNames = {"clasping", "spreading", "reflexed"};

void CheckName(const SpecReader& r, const YAML::Node& node, const std::string& name,
               const std::vector<std::string>& valid, const std::string& what) {
    if (std::find(valid.begin(), valid.end(), name) != valid.end()) return;
    const std::string hint = Closest(name, valid);
    r.Fail(node, "unknown strawberry " + what + " '" + name + "'" +
                     (hint.empty() ? " (valid: " + JoinKeys(valid) + ")"
                                   : " (did you mean '" + hint + "'?)"));
}

// A strawberry name of `valid`; an unknown one fails at the key's value, as written.
NameChoice ReadBerryName(const SpecReader& r, const SpecMap& procedural, const char* key,
                         const std::vector<std::string>& valid, const std::string& what) {
    const YAML::Node at = procedural.Given(key);
    return procedural.Names(key, what, [&](const std::string& name, const YAML::Node&) {
        CheckName(r, at, name, valid, what);
    });
}

// The keys that keep the class default (DefaultStrawberry) when left out.
constexpr std::pair<const char*, std::optional<Scalar> ProceduralBerrySpec::*> kShapeKeys[] = {
    {"length_to_width", &ProceduralBerrySpec::length_to_width},
    {"widest_point", &ProceduralBerrySpec::widest_point},
    {"tip_exponent", &ProceduralBerrySpec::tip_exponent},
    {"shoulder_exponent", &ProceduralBerrySpec::shoulder_exponent},
    {"shoulder_plateau", &ProceduralBerrySpec::shoulder_plateau},
    {"calyx_cavity", &ProceduralBerrySpec::calyx_cavity},
    {"neck_band", &ProceduralBerrySpec::neck_band},
    {"ellipticity", &ProceduralBerrySpec::ellipticity},
    {"lobe_amplitude", &ProceduralBerrySpec::lobe_amplitude},
    {"noise_amplitude", &ProceduralBerrySpec::noise_amplitude},
    {"sepal_count", &ProceduralBerrySpec::sepal_count},
    {"calyx_ratio", &ProceduralBerrySpec::calyx_ratio},
    {"peduncle_length_m", &ProceduralBerrySpec::peduncle_length_m},
    {"peduncle_radius_m", &ProceduralBerrySpec::peduncle_radius_m},
    {"roughness", &ProceduralBerrySpec::roughness},
    {"specular", &ProceduralBerrySpec::specular},
    {"notch", &ProceduralBerrySpec::notch},
    {"shoulder_tilt", &ProceduralBerrySpec::shoulder_tilt},
    {"tip_offset", &ProceduralBerrySpec::tip_offset},
    {"hue_deg", &ProceduralBerrySpec::hue_deg},
    {"saturation", &ProceduralBerrySpec::saturation},
    {"value", &ProceduralBerrySpec::value},
    {"achene_darkening", &ProceduralBerrySpec::achene_darkening},
};

ProceduralBerrySpec ReadProcedural(const SpecReader& r, const YAML::Node& node) {
    const SpecMap m(r, node, "fruit[].procedural");
    ProceduralBerrySpec p;
    p.loc = m.Loc();
    p.shape = ReadBerryName(r, m, "shape", kShapeNames, "shape");
    p.width_m = m.Distribution("width_m");
    for (const auto& [key, field] : kShapeKeys) {
        if (m.Given(key)) p.*field = m.Distribution(key);
    }
    if (m.Given("translucency")) p.translucency = m.Distribution("translucency");
    p.ripeness = m.Distribution("ripeness");
    p.bend = m.Distribution("bend");
    p.achene_count = m.Distribution("achene_count");
    if (m.Given("achene_insertion")) {
        p.achene_insertion =
            ReadBerryName(r, m, "achene_insertion", kAcheneInsertionNames, "achene insertion");
    }
    if (m.Given("sepal_attitude")) {
        p.sepal_attitude =
            ReadBerryName(r, m, "sepal_attitude", kSepalAttitudeNames, "sepal attitude");
    }
    p.lod = m.Distribution("lod");
    p.calyx = m.Bool("calyx");
    for (const char* key : {"sepal_count", "sepal_attitude", "calyx_ratio"}) {
        if (!p.calyx && m.Given(key)) {
            r.Fail(m.Given(key), std::string("fruit[].procedural.") + key +
                                     " shapes the sepals that calyx: false leaves out; keep one");
        }
    }
    p.peduncle = m.Bool("peduncle");
    p.picking_offset_m = m.Distribution("picking_offset_m");
    for (const char* key : {"peduncle_length_m", "peduncle_radius_m", "picking_offset_m"}) {
        if (!p.peduncle && m.Given(key)) {
            r.Fail(m.Given(key), std::string("fruit[].procedural.") + key +
                                     " shapes a stalk that peduncle: false leaves out; keep one");
        }
    }
    // The stalk's length when left out: StrawberryParams' default, the same for every shape.
    const double shortest = p.peduncle_length_m ? p.peduncle_length_m->Lowest() : StrawberryParams{}.peduncle_length_m;
    const bool stalk = p.peduncle && !(p.peduncle_length_m && p.peduncle_length_m->Highest() == 0);
    if (stalk && p.picking_offset_m.Highest() > shortest) {
        char message[320];
        std::snprintf(message, sizeof message,
                      "fruit[].procedural.picking_offset_m can be %g m, beyond the shortest stalk (peduncle_length_m "
                      "can be %g m): the picking point must lie on the stalk; lower picking_offset_m or raise "
                      "peduncle_length_m's lowest value",
                      p.picking_offset_m.Highest(), shortest);
        r.Fail(m.Given("picking_offset_m") ? m.Given("picking_offset_m") : m.Given("peduncle_length_m"), message);
    }
    p.variants = static_cast<int>(m.Integer("variants"));
    return p;
}

// An exclude region's [min, max] of `key` (azimuth_deg or elevation_deg).
std::pair<double, double> ReadAngles(const SpecReader& r, const SpecMap& m, const char* key) {
    const YAML::Node range = m.Value(key);
    if (!range.IsSequence() || range.size() != 2)
        r.Fail(range, m.Path(key) + " must be [min, max]");
    const double lo = r.Number(range[0], m.Path(key), m.Row(key).range);
    const double hi = r.Number(range[1], m.Path(key), m.Row(key).range);
    if (lo >= hi) {
        r.Fail(range, m.Path(key) + " min must be below max; swap them or widen the range");
    }
    return {lo, hi};
}

std::vector<OrientationRegion> ReadExclude(const SpecReader& r, const YAML::Node& list) {
    if (!list.IsSequence()) {
        r.Fail(list,
               "exclude must be a list of {azimuth_deg: [min, max], elevation_deg: "
               "[min, max]}");
    }
    std::vector<OrientationRegion> regions;
    for (const auto& node : list) {
        const SpecMap m(r, node, "exclude[]");
        OrientationRegion g;
        g.loc = m.Loc();
        std::tie(g.azimuth_min_deg, g.azimuth_max_deg) = ReadAngles(r, m, "azimuth_deg");
        std::tie(g.elevation_min_deg, g.elevation_max_deg) = ReadAngles(r, m, "elevation_deg");
        regions.push_back(g);
    }
    return regions;
}

// The fruit's `direction` and `orientation`.
OrientationSpec ReadOrientation(const SpecReader& r, const SpecMap& fruit) {
    OrientationSpec o;
    o.loc = fruit.Loc();
    if (fruit.Given("direction") && fruit.Given("orientation")) {
        r.Fail(fruit.Given("orientation"), "a fruit has both direction and orientation; keep one");
    }
    o.direction = fruit.Vector("direction");
    if (IsConstantZero(o.direction)) {
        r.Fail(fruit.Given("direction"), "fruit[].direction must not be zero");
    }
    const YAML::Node node = fruit.Given("orientation");
    if (!node) return o;
    o.loc = r.Loc(node);
    if (node.IsScalar()) {
        if (node.Scalar() != "uniform") {
            r.Fail(node,
                   "fruit[].orientation must be uniform, {hanging: {spread_deg}} or "
                   "{uniform: {exclude: [...]}}");
        }
        o.mode = OrientationSpec::Mode::kUniform;
        return o;
    }
    const SpecMap m(r, node, "fruit[].orientation");
    if (node.size() != 1) {
        r.Fail(node, "fruit[].orientation takes exactly one of uniform, hanging, fixed");
    }
    const auto entry = *node.begin();
    const std::string mode = entry.first.as<std::string>();
    if (mode == "fixed") {
        o.direction = m.Vector("fixed");
        return o;
    }
    o.mode = mode == "uniform" ? OrientationSpec::Mode::kUniform : OrientationSpec::Mode::kHanging;
    // `hanging:` with nothing after it takes every default.
    const YAML::Node body =
        entry.second.IsNull() ? YAML::Node(YAML::NodeType::Undefined) : entry.second;
    const SpecMap b(r, body, "fruit[].orientation." + mode);
    if (o.mode == OrientationSpec::Mode::kHanging) o.spread_deg = b.Distribution("spread_deg");
    if (const YAML::Node exclude = b.Given("exclude")) o.exclude = ReadExclude(r, exclude);
    return o;
}

// The spec's `stem` and `tip`: both or neither.
std::optional<FruitMesh::StemTip> ReadAxis(const SpecReader& r, const SpecMap& m) {
    // Without both, the mesh file's stem and tip nodes give the axis (checked when it loads).
    if (!m.Given("stem") && !m.Given("tip")) return std::nullopt;
    const std::string given = m.Given("stem") ? "stem" : "tip";
    const std::string missing = m.Given("stem") ? "tip" : "stem";
    if (!m.Given(missing)) {
        r.Fail(m.Given(given), "fruit[]." + given + " needs fruit[]." + missing +
                                   " too (or neither: then the mesh file's empty 'stem' "
                                   "and 'tip' nodes give the axis)");
    }
    const FruitMesh::StemTip axis{m.Vector3("stem"), m.Vector3("tip")};
    if ((axis.tip - axis.stem).norm() < 1e-9) {
        r.Fail(m.Given("tip"),
               "fruit[].tip must differ from fruit[].stem: they define the fruit's axis");
    }
    return axis;
}

// The mesh `name` in `folder` (relative to the spec's folder), which must be a file; `named_at`
// is the spec's node that names it, `line` the library line ("" for the spec's own).
FruitMesh MeshAt(const SpecReader& r, const YAML::Node& named_at,
                 const std::filesystem::path& folder, const std::string& name,
                 const std::string& line) {
    FruitMesh mesh;
    mesh.as_written = (folder / name).string();
    mesh.file = ExistingFile(r, named_at, mesh.as_written, "mesh file '" + name + "'", line);
    mesh.loc = r.Loc(named_at);
    mesh.line = line;
    mesh.scale = 1;
    return mesh;
}

// A library line's 3-vector `key`, if it has one.
std::optional<Eigen::Vector3d> LineVector(const SpecReader& r, const YAML::Node& at,
                                          const std::string& line, const nlohmann::json& j,
                                          const char* key) {
    if (!j.contains(key)) return std::nullopt;
    const nlohmann::json& v = j[key];
    if (!v.is_array() || v.size() != 3 ||
        !std::all_of(v.begin(), v.end(), [](const auto& x) { return x.is_number(); })) {
        r.Fail(at, line + "'" + key + "' must be a list of 3 numbers");
    }
    return Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
}

// `library: FILE.jsonl`: one JSON object a line (assets/strawberry/library.jsonl's format), its
// mesh relative to the library's folder, with optional stem, tip and scale; other fields are
// the library's own. The spec's stem, tip and scale override every line's.
std::vector<FruitMesh> ReadLibrary(const SpecReader& r, const SpecMap& m) {
    const YAML::Node node = m.Given("library");
    const std::string name = m.String("library");
    const std::filesystem::path file = r.file().parent_path() / name;
    std::ifstream in(file);
    if (!std::filesystem::is_regular_file(file) || !in) {
        r.Fail(node, "library file '" + name + "' not found (looked for " + file.string() +
                         "; paths are relative to the spec's folder)");
    }
    const Range scale_range = m.Row("scale").range;
    std::vector<FruitMesh> meshes;
    int number = 0;
    for (std::string text; std::getline(in, text);) {
        ++number;
        if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
        const std::string line = "library '" + name + "' line " + std::to_string(number) + ": ";
        nlohmann::json j;
        try {
            j = nlohmann::json::parse(text);
        } catch (const nlohmann::json::parse_error& e) {
            r.Fail(node, line + "not JSON at column " + std::to_string(e.byte) +
                             " (each line is one object: {\"mesh\": ..., \"stem\": [x, y, z], "
                             "\"tip\": [x, y, z]})");
        }
        if (!j.is_object() || !j.contains("mesh") || !j["mesh"].is_string()) {
            r.Fail(node, line + "needs \"mesh\": a path relative to the library's folder");
        }
        FruitMesh mesh = MeshAt(r, node, std::filesystem::path(name).parent_path(),
                                j["mesh"].get<std::string>(), line);
        const auto stem = LineVector(r, node, line, j, "stem");
        const auto tip = LineVector(r, node, line, j, "tip");
        if (stem.has_value() != tip.has_value()) {
            r.Fail(node, line + "gives " + (stem ? "stem" : "tip") + " without " +
                             (stem ? "tip" : "stem") + "; give both or neither");
        }
        if (stem) {
            if ((*tip - *stem).norm() < 1e-9) r.Fail(node, line + "tip must differ from stem");
            mesh.axis = FruitMesh::StemTip{*stem, *tip};
        }
        if (j.contains("scale")) {
            const nlohmann::json& s = j["scale"];
            if (!s.is_number() || !(s.get<double>() >= scale_range.lo) ||
                !(s.get<double>() <= scale_range.hi)) {
                r.Fail(node, line + "scale must be a number in [" + FormatNumber(scale_range.lo) +
                                 ", " + FormatNumber(scale_range.hi) + "]");
            }
            mesh.scale = s.get<double>();
        }
        meshes.push_back(std::move(mesh));
    }
    if (meshes.empty()) r.Fail(node, "library '" + name + "' lists no meshes");
    return meshes;
}

// `mesh` (a path or {choice: [paths], weights: [...]}) or `library`, with the spec's axis and
// scale over each mesh's.
void ReadMeshes(const SpecReader& r, const SpecMap& m, FruitSpec& f) {
    if (m.Given("library")) {
        f.meshes = ReadLibrary(r, m);
        f.mesh_index.kind = Scalar::Kind::kChoice;
        f.mesh_index.loc = r.Loc(m.Given("library"));
        for (size_t i = 0; i < f.meshes.size(); ++i) {
            f.mesh_index.choices.push_back(static_cast<double>(i));
        }
    } else {
        m.Required("mesh", "a fruit (or give 'library' or 'procedural')");
        f.mesh_index = m.Names("mesh", "mesh", [&](const std::string& name,
                                                   const YAML::Node& node) {
            f.meshes.push_back(MeshAt(r, node, "", name, ""));
        }).index;
    }
    const std::optional<FruitMesh::StemTip> axis = ReadAxis(r, m);
    for (FruitMesh& mesh : f.meshes) {
        if (axis) mesh.axis = axis;
        if (m.Given("scale")) mesh.scale = m.Number("scale");
    }
}

// `fruit[].material`: each value drawn per instance over the mesh file's material.
FruitMaterialSpec ReadMaterial(const SpecReader& r, const YAML::Node& node) {
    const SpecMap m(r, node, "fruit[].material");
    FruitMaterialSpec material;
    material.loc = m.Loc();
    if (m.Given("color")) material.color = m.DrawnColor("color");
    material.tint = m.DrawnColor("tint");
    if (m.Given("roughness")) material.roughness = m.Distribution("roughness");
    if (m.Given("specular")) material.specular = m.Distribution("specular");
    if (m.Given("translucency")) material.translucency = m.Distribution("translucency");
    return material;
}

FruitSpec ReadFruitGroup(const SpecReader& r, const YAML::Node& node) {
    const SpecMap m(r, node, "fruit[]");
    FruitSpec f;
    f.loc = m.Loc();
    f.count = m.Distribution("count");
    if (f.count.Highest() > kMaxFruitPerFrame) {
        const int64_t most = std::llround(std::min(f.count.Highest(), 1e18));
        r.Fail(m.Given("count"),
               FruitLimit("fruit[].count can reach " + std::to_string(most) + ", above"));
    }
    std::vector<std::string> sources;
    for (const char* key : {"mesh", "library", "procedural"}) {
        if (m.Given(key)) sources.push_back(key);
    }
    if (sources.size() > 1) {
        r.Fail(m.Given(sources[1]),
               "a fruit has both " + sources[0] + " and " + sources[1] + "; keep one");
    }
    if (const YAML::Node p = m.Given("procedural")) {
        f.procedural = ReadProcedural(r, p);
        for (const char* key : {"stem", "tip", "scale", "material"}) {
            if (m.Given(key)) {
                r.Fail(m.Given(key), std::string("'") + key +
                                         "' belongs to a mesh fruit; a procedural berry knows "
                                         "its own stem and tip, and takes its colour from "
                                         "ripeness and its material from procedural.roughness, "
                                         "procedural.specular and procedural.translucency");
            }
        }
    } else {
        ReadMeshes(r, m, f);
    }
    if (const YAML::Node material = m.Given("material")) f.material = ReadMaterial(r, material);
    const YAML::Node position = m.Required("position", "a fruit");
    if (position.IsScalar() && position.Scalar() == "on_plants") {
        f.on_plants = true;
    } else {
        if (!position.IsSequence()) {
            r.Fail(position,
                   "fruit[].position must be [x, y, z] (numbers or distributions) or "
                   "on_plants");
        }
        f.position = m.Vector("position");
    }
    f.orientation = ReadOrientation(r, m);
    f.spin_deg = m.Distribution("spin_deg");
    if (const YAML::Node range = m.Given("occlusion")) {
        if (!range.IsSequence() || range.size() != 2) {
            r.Fail(range,
                   "fruit[].occlusion must be [min, max], fractions of the fruit hidden "
                   "(0 to 1)");
        }
        const Range fraction = m.Row("occlusion").range;
        f.occlusion =
            OcclusionRange{r.Number(range[0], m.Path("occlusion"), fraction),
                           r.Number(range[1], m.Path("occlusion"), fraction), r.Loc(range)};
        if (f.occlusion->min > f.occlusion->max) {
            r.Fail(range, "fruit[].occlusion min is above max; swap them");
        }
    }
    return f;
}

}  // namespace

std::vector<FruitSpec> ReadFruit(const SpecReader& r, const YAML::Node& list) {
    if (!list.IsSequence()) r.Fail(list, "fruit must be a list of fruit groups");
    if (list.size() == 0) {
        r.Fail(list, "fruit is empty: a dataset needs at least one fruit to annotate");
    }
    std::vector<FruitSpec> groups;
    double most = 0;
    for (const auto& node : list) {
        groups.push_back(ReadFruitGroup(r, node));
        most += groups.back().count.Highest();
    }
    if (most > kMaxFruitPerFrame) {
        r.Fail(list, FruitLimit("up to " + std::to_string(static_cast<int64_t>(most)) +
                                " fruit per frame exceed"));
    }
    if (most < 1) {
        r.Fail(list,
               "every fruit count is 0: a dataset needs at least one fruit to annotate; "
               "raise a fruit[].count above 0");
    }
    return groups;
}

}  // namespace berrysynth::scene
