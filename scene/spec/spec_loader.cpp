// The only reader of YAML scene specs. Every value is checked at load time, with the location it
// came from, so that nothing after the loader ever sees an invalid spec. This file reads the top
// level: includes, overrides, seed and frames, and the checks between sections; each section has
// a file of its own (spec_sections.h), and every key's type, range and default is a row of
// spec_keys.cpp.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "scene/procedural/foliage.h"
#include "scene/spec/spec_sections.h"

namespace berrysynth::scene {
namespace {

// `include: base.yaml` loads a complete base spec; each top-level section this file gives
// replaces the base's section whole, the others are inherited (docs/scene-spec.md).
SceneSpec Parse(const std::string& yaml_text, const std::filesystem::path& name,
                std::vector<std::filesystem::path>& include_stack,
                const std::vector<SpecOverride>& overrides) {
    SpecReader r(name);
    YAML::Node root;
    try {
        root = YAML::Load(yaml_text);
    } catch (const YAML::ParserException& e) {
        ThrowAt({name.string(), e.mark.line + 1, e.mark.column + 1}, "YAML syntax error: " + e.msg);
    }
    if (!root || root.IsNull()) {
        ThrowAt({name.string(), 1, 1}, "the spec is empty; see docs/scene-spec.md");
    }
    // An override of a section that this file leaves to its include goes to the included spec.
    std::vector<SpecOverride> inherited;
    for (const SpecOverride& o : root.IsMap() ? overrides : std::vector<SpecOverride>{}) {
        const YAML::Node& top = root;
        if (top["include"] && !top[o.path.substr(0, o.path.find('.'))]) {
            inherited.push_back(o);
        } else {
            ApplyOverride(r, root, o);
        }
    }
    const SpecMap top(r, root, "");

    SceneSpec spec;
    YAML::Emitter resolved;  // this file's YAML, or the base's with this file's sections put in
    const YAML::Node include = top.Given("include");
    if (include) {
        const std::filesystem::path path = name.parent_path() / top.String("include");
        const std::filesystem::path canonical = std::filesystem::weakly_canonical(path);
        std::string chain;
        for (const auto& p : include_stack) chain += p.filename().string() + " -> ";
        if (std::find(include_stack.begin(), include_stack.end(), canonical) !=
            include_stack.end()) {
            r.Fail(include, "include cycle: " + chain + canonical.filename().string() +
                                "; remove one of the includes");
        }
        if (!std::filesystem::is_regular_file(path)) {
            r.Fail(include, "included spec '" + include.Scalar() + "' not found (looked for " +
                                path.string() + ")");
        }
        include_stack.push_back(canonical);
        spec = Parse(ReadSpecText(path, path.string() + ": cannot read the included spec"), path,
                     include_stack, inherited);
        include_stack.pop_back();
        // A fresh node, never assigned from `root`: yaml-cpp's Node assignment aliases.
        YAML::Node merged = YAML::Load(spec.source_yaml);
        for (const auto& entry : root) {
            const std::string key = entry.first.as<std::string>();
            if (key != "include") merged[key] = entry.second;
        }
        resolved << merged;
    } else {
        resolved << root;
    }
    spec.file = name;
    // Without an include every section is read, those left out at their defaults.
    const auto own = [&](const char* section) { return top.Given(section) || !include; };
    if (own("seed")) spec.seed = static_cast<uint64_t>(top.Integer("seed"));
    if (own("frames")) {
        const YAML::Node frames = top.Value("frames");
        if (r.Number(frames, "frames") > kMaxFrames) {
            r.Fail(frames, "frames " + frames.Scalar() + " is above the limit of " +
                               std::to_string(kMaxFrames) +
                               " frames per dataset, which cannot be raised: annotations.json "
                               "holds every frame and is built in memory; render several "
                               "datasets with different seeds");
        }
        spec.frames = top.Integer("frames");
    }
    if (own("camera")) spec.camera = ReadCamera(r, top.Required("camera", "the spec"));
    if (own("background")) spec.background = ReadBackground(r, top.Given("background"));
    if (own("ambient")) spec.ambient = ReadAmbient(r, top.Given("ambient"));
    if (const YAML::Node lights = top.Given("lights")) spec.lights = ReadLights(r, lights);
    if (spec.ambient.environment && !spec.background.images.empty()) {
        ThrowAt(spec.background.images_loc,
                "background.images: ambient.environment is the background where rays escape; "
                "remove one of them");
    }
    if (own("fruit")) spec.fruit = ReadFruit(r, top.Required("fruit", "the spec"));
    if (const YAML::Node foliage = top.Given("foliage")) spec.foliage = ReadFoliage(r, foliage);
    if (const YAML::Node meshes = top.Given("scene_meshes")) spec.scene_meshes = ReadSceneMeshes(r, meshes);
    if (own("sensor")) spec.sensor = ReadSensor(r, top.Given("sensor"));
    // Every on_plants fruit takes a truss point of its own; flowers take theirs first.
    long plants = 0, free_points = 0, hanging = 0;
    bool mesh_plants = false;
    for (const FoliageSpec& g : spec.foliage) {
        const long count = std::lround(g.count.Lowest());
        plants += count;
        free_points += count * (g.LeastTrussPoints() - std::lround(g.flowers.Highest()));
        mesh_plants = mesh_plants || g.mesh;
    }
    for (const FruitSpec& f : spec.fruit) {
        if (!f.on_plants) continue;
        if (plants < 1) {
            ThrowAt(f.loc,
                    "fruit[].position: on_plants needs at least one plant in every frame; "
                    "add a foliage group with count >= 1");
        }
        hanging += std::lround(f.count.Highest());
        if (hanging > free_points) {
            ThrowAt(f.loc, "fruit[].position: the trusses cannot hold the requested fruit: up to " +
                               std::to_string(hanging) + " on_plants fruit in a frame (fruit[].count at its highest) but " +
                               std::to_string(free_points) + " free truss points (each foliage[].count at its lowest times " +
                               std::to_string(kFruitPerTruss) +
                               " per truss times truss_count at its lowest, less flowers at their highest); "
                               "raise foliage[].count or truss_count, or lower the fruit counts or flowers" +
                               (mesh_plants ? "; a foliage[].mesh plant holds one at each of its group's truss_points, none where the group lists none" : ""));
        }
    }
    if (spec.sensor.stereo_depth && !spec.camera.realsense) {
        ThrowAt(spec.sensor.loc,
                std::string("sensor.depth_noise: ") +
                    kDepthModelNames[static_cast<int>(spec.sensor.depth_model.Highest())] +
                    " needs camera.preset (the stereo baseline comes from the camera model)");
    }
    if (spec.sensor.depth_alignment == DepthAlignment::kDepth && !spec.sensor.stereo_depth) {
        ThrowAt(spec.sensor.alignment_loc,
                "sensor.depth_alignment: depth needs sensor.depth_noise: realsense (ideal depth "
                "has no depth imager of its own: it is rendered on the colour grid)");
    }
    if (own("output")) spec.output = ReadOutput(r, top.Given("output"));
    if (spec.output.ir_images && spec.sensor.depth_model.Lowest() != kActiveStereoDepthModel) {
        ThrowAt(spec.output.ir_images_loc,
                "output.ir_images needs sensor.depth_noise: active_stereo in every frame (only "
                "active stereo renders the IR pair, and ir_left/ holds one image per frame)");
    }
    if (own("render")) spec.render = ReadRender(r, top.Given("render"));
    spec.source_yaml = resolved.c_str();
    return spec;
}

}  // namespace

bool OrientationRegion::Contains(double azimuth_deg, double elevation_deg) const {
    return azimuth_deg >= azimuth_min_deg && azimuth_deg <= azimuth_max_deg &&
           elevation_deg >= elevation_min_deg && elevation_deg <= elevation_max_deg;
}

SceneSpec ParseSceneSpec(const std::string& yaml_text, const std::filesystem::path& name,
                         const std::vector<SpecOverride>& overrides) {
    std::vector<std::filesystem::path> stack{std::filesystem::weakly_canonical(name)};
    return Parse(yaml_text, name, stack, overrides);
}

std::string ResolvedSpecYaml(const SceneSpec& spec) {
    YAML::Node root = YAML::Load(spec.source_yaml);
    root["seed"] = spec.seed;
    root["frames"] = spec.frames;
    YAML::Emitter out;
    out << root;
    return std::string("# Resolved by berrysynth from ") + spec.file.filename().string() + "\n" +
           out.c_str() + "\n";
}

SceneSpec LoadSceneSpec(const std::filesystem::path& path,
                        const std::vector<SpecOverride>& overrides) {
    return ParseSceneSpec(
        ReadSpecText(path, path.string() + ": cannot read the spec file (does it exist?)"), path,
        overrides);
}

}  // namespace berrysynth::scene
