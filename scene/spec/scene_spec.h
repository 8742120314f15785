// The scene spec as plain data: what the YAML says, validated, every value with its location.
// docs/scene-spec.md documents each key; spec_loader.cpp, with the section readers it calls, is
// the only reader of YAML. A field that a key sets takes the key's default from the key table
// (spec_keys.cpp) when the spec leaves the key out, so `{}` here only keeps the struct
// initialised; the defaults written here are the linear colours, which no sRGB value in the
// table would give exactly.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "scene/camera.h"
#include "scene/camera_presets.h"
#include "scene/category.h"
#include "scene/environment.h"
#include "scene/error.h"
#include "scene/mesh.h"
#include "scene/procedural/ground.h"
#include "scene/spec/scalar.h"

namespace berrysynth::scene {

using Vec3Spec = std::array<Scalar, 3>;

struct LookAtSpec {
    Vec3Spec eye;
    Vec3Spec target;
    Eigen::Vector3d up;
    FileLoc loc;
};

// The camera on a sphere around a target: azimuth about world +Z from +X, elevation above
// the target's horizontal plane, roll about the viewing axis.
struct OrbitSpec {
    Vec3Spec target;
    Scalar distance_m, azimuth_deg, elevation_deg, roll_deg;
    FileLoc loc;
};

// camera.intrinsics' values that a spec may draw per frame, in the order they draw.
struct IntrinsicsSpec {
    Scalar fx, fy, cx, cy;
    std::array<Scalar, 5> coeffs;  // k1, k2, p1, p2, k3
};

struct CameraSpec {
    // With drawn_intrinsics: each drawn value's lowest (a coefficient's bound farther from 0).
    CameraIntrinsics intrinsics;
    std::optional<IntrinsicsSpec> drawn_intrinsics;  // set when one of them is a distribution
    std::optional<RealSensePreset> realsense;  // set by `preset`: the unit and its depth stream
    // camera.preset.units: how many factory calibrations a run draws (scene::DrawRealSenseUnit);
    // 0: one per frame; absent: the nominal preset.
    std::optional<int> units;
    std::optional<LookAtSpec> look_at;  // exactly one of look_at and orbit
    std::optional<OrbitSpec> orbit;
    FileLoc loc;
};

// A colour that a spec may draw (docs/scene-spec.md, "Numbers and distributions"): `[r, g, b]`,
// each channel an sRGB number or distribution in [0, 1], or `{base: [r, g, b], hue_deg,
// saturation, value}`, a jitter in HSV around the base (scene::HsvJitter). Read by
// SpecMap::DrawnColor, drawn by DrawColor in sampler.cpp; every drawn value is recorded under the
// key's path (`ambient.sky.0`, `ambient.sky.base.0`, `ambient.sky.hue_deg`).
struct ColorSpec {
    Vec3Spec srgb;  // the channels; with `hsv`, the base that the jitter moves
    struct Hsv {
        Scalar hue_deg, saturation, value;
    };
    std::optional<Hsv> hsv;
    // Set when nothing in it is drawn: the linear colour, converted once when the spec loads.
    std::optional<Eigen::Vector3f> constant;

    // A colour given in linear RGB: the defaults that no sRGB value converts to exactly.
    static ColorSpec Linear(const Eigen::Vector3f& linear) {
        ColorSpec c;
        c.constant = linear;
        return c;
    }
};

// lights[].type's names, by the number that a light draws (images[].draws records it).
inline constexpr const char* kLightTypeNames[] = {"directional", "point"};
inline constexpr double kPointLight = 1;

// An entry of `lights`: `count` lights of one kind, each drawing its own type, direction or
// position, intensity and colour.
struct LightSpec {
    Scalar count;  // lights per frame, rounded
    Scalar type;   // an index into kLightTypeNames: a constant, or a choice drawn per light
    Vec3Spec direction;  // directional: the direction the light travels, world frame
    Vec3Spec position;   // point: world position, metres
    ColorSpec color;
    std::optional<Scalar> temperature_k;  // tints `color` by a black body's (scene/color.h)
    Scalar intensity;                // directional: irradiance scale; point: at 1 m
    bool shadows{};                  // ray-cast shadows in the RGB image
    FileLoc loc;
};

// Colour temperatures a spec may name (lights, white balance): where scene/color.h's black-body
// fit holds and blue stays positive.
inline constexpr double kMinTemperatureK = 2000;
inline constexpr double kMaxTemperatureK = 15000;

// ambient.environment: a panorama that is the background and lights surfaces instead of sky
// and ground (scene/environment.h).
struct EnvironmentSpec {
    std::shared_ptr<const Panorama> panorama;
    Scalar rotation_deg;  // about world +Z, drawn per frame
    Scalar intensity;     // scales the panorama's radiance, seen and as light
    FileLoc loc;
};

struct AmbientSpec {
    ColorSpec sky = ColorSpec::Linear({0.35f, 0.4f, 0.5f});  // from above
    ColorSpec ground = ColorSpec::Linear({0.15f, 0.12f, 0.1f});  // from below
    Scalar intensity;
    std::optional<EnvironmentSpec> environment;
};

struct BackgroundSpec {
    ColorSpec color = ColorSpec::Linear({0.45f, 0.55f, 0.7f});  // where no object is hit
    // `images`: a folder, or a list of {folder, weight}. Each frame draws a folder (`folder`: a
    // choice of its index) and one of its pictures (sorted), shown behind everything instead of
    // `color`, cut out and jittered as the fields after it draw (FrameDescription::BackgroundImage).
    std::vector<std::vector<std::filesystem::path>> images;  // per folder
    Scalar folder;
    FileLoc images_loc;
    Scalar crop_scale, crop_x, crop_y;
    Scalar flip_horizontal, flip_vertical;  // a choice of 0 and 1, weighted by the probability
    Scalar brightness, contrast, saturation, hue_deg;  // background.jitter
    // A ground plane at z = ground_height_m when `grounds` is not empty; the fields below it
    // are set only with the plane. Each frame draws its surface, grounds[ground]
    // (background.ground.material: a name or a choice of them).
    struct GroundSurface {
        GroundKind kind{};
        // Linear: the material's, or `color`'s when it is constant; white when it is drawn,
        // which tints the plane per frame.
        Eigen::Vector3f color;
        Material material;
    };
    std::optional<ColorSpec> ground_color;  // background.ground.color: every material's
    std::vector<GroundSurface> grounds;
    Scalar ground;
    bool ground_texture{};  // each kind's procedural tile (scene/procedural/ground.h)
    double ground_height_m{};
    double ground_size_m{};
    FileLoc loc;
};

// A name drawn per instance: names[index] (`key: name` or `key: {choice: [...], weights: [...]}`).
struct NameChoice {
    std::vector<std::string> names;
    Scalar index;  // a choice of 0 .. names.size() - 1
};

// Parameters of procedural strawberries, each drawn per instance (scene/procedural/strawberry.h).
// Each is named as its StrawberryParams field; an absent optional keeps DefaultStrawberry's
// value for the instance's shape and draws nothing.
struct ProceduralBerrySpec {
    NameChoice shape;
    Scalar width_m, ripeness, lod, bend, achene_count;
    std::optional<Scalar> length_to_width, widest_point, tip_exponent, shoulder_exponent,
        shoulder_plateau, calyx_cavity, neck_band, ellipticity, lobe_amplitude, noise_amplitude,
        sepal_count, calyx_ratio, peduncle_length_m, peduncle_radius_m, roughness, specular, notch,
        shoulder_tilt, tip_offset, hue_deg, saturation, value, achene_darkening;
    // Not a StrawberryParams field: drawn per instance into MaterialOverride::translucency, so
    // that berries of `variants` share their mesh whatever their translucency.
    std::optional<Scalar> translucency;
    std::optional<NameChoice> achene_insertion, sepal_attitude;
    bool peduncle{};  // a fruit stalk, as its own instance
    bool calyx{};     // sepals (false: a bare body)
    // Drawn per fruit: its peduncle's picking point, this far along the stalk from the calyx
    // (DATASET.md version 2); never beyond the shortest stalk the group can draw.
    Scalar picking_offset_m;
    // 0: every instance draws its own berry. N > 0: the group draws N berries once per run (from
    // the spec seed) and each instance takes one of them, so meshes are generated once and cached.
    int variants{};
    FileLoc loc;
};

// A region of the camera-frame (azimuth, elevation) state space (DATASET.md conventions).
struct OrientationRegion {
    double azimuth_min_deg, azimuth_max_deg, elevation_min_deg, elevation_max_deg;
    FileLoc loc;
    bool Contains(double azimuth_deg, double elevation_deg) const;
};

struct OrientationSpec {
    enum class Mode {
        kFixed,    // `direction`, world frame (components may be distributions)
        kUniform,  // uniform on the sphere
        kHanging,  // tip down (world -Z), tilted by a half-normal angle of `spread_deg`
    };
    Mode mode = Mode::kFixed;
    Vec3Spec direction;
    Scalar spread_deg;  // kHanging only
    std::vector<OrientationRegion> exclude;  // resampled until outside all of them
    FileLoc loc;
};

struct OcclusionRange {
    double min = 0, max = 1;
    FileLoc loc;
};

// A mesh a fruit group may draw (`mesh`, one of `mesh.choice`, or a line of `library`).
struct FruitMesh {
    std::filesystem::path file;  // resolved against the spec's (or the library's) folder
    std::string as_written;  // recorded in annotations: relative to the spec's folder
    FileLoc loc;  // where errors in the mesh file point: the spec's `mesh:` or `library:` value
    std::string line;  // "library 'FILE' line N: " for a library line, else "": message prefix
    // The fruit axis in mesh coordinates (before scale). Unset: the mesh file's empty `stem` and
    // `tip` nodes give it (scene/mesh_loader.h); set, it overrides them.
    struct StemTip {
        Eigen::Vector3d stem;
        Eigen::Vector3d tip;
    };
    std::optional<StemTip> axis;
    double scale{};  // mesh units to metres
};

// A mesh fruit's material over its file's (`fruit[].material`), drawn per instance; unset
// fields keep the file's.
struct FruitMaterialSpec {
    std::optional<ColorSpec> color;  // replaces the file's colours
    ColorSpec tint;  // multiplies them (after `color`)
    std::optional<Scalar> roughness, specular, translucency;
    FileLoc loc;
};

// A group of `count` fruit drawn alike: mesh files or procedural berries.
struct FruitSpec {
    Scalar count;
    // Empty for procedural. More than one: each instance draws one, index `mesh_index`.
    std::vector<FruitMesh> meshes;
    Scalar mesh_index;  // a choice of 0 .. meshes.size() - 1
    std::optional<FruitMaterialSpec> material;
    std::optional<ProceduralBerrySpec> procedural;
    Vec3Spec position;            // world, metres: where the model origin (bbox centre) goes
    bool on_plants = false;       // `position: on_plants`: hang from the plants' truss points
    OrientationSpec orientation;
    Scalar spin_deg;              // rotation about the stem-to-tip axis
    // `occlusion: [min, max]`: each fruit of the group is re-placed until the share of its
    // in-image silhouette hidden by other things (1 - visib_fract) lies in this range.
    std::optional<OcclusionRange> occlusion;
    FileLoc loc;
};

// A mesh file that is not fruit (foliage[].mesh, scene_meshes[].mesh), read by LoadMesh as fruit
// meshes are: its textures and material as the file gives them.
struct SceneMeshFile {
    std::filesystem::path file;  // resolved against the spec's folder
    std::string as_written;      // relative to the spec's folder: the asset's name
    FileLoc loc;                 // the spec's `mesh:` value, where errors in the file point
    double scale{};              // mesh units to metres
    bool y_up{};                 // `up_axis: y`: the file's +Y turned into +Z (after the scale)
};

// A group of `count` procedural strawberry plants (scene/procedural/foliage.h): leaf rosettes
// whose crowns stand at `position`, turned by `yaw_deg` about world +Z.
struct FoliageSpec {
    Scalar count;
    Vec3Spec position;  // world, metres: the crown; leaves rise from it along +Z
    Scalar yaw_deg, leaf_count, leaflet_length_m, lod;
    // Drawn per plant into scene::PlantParams (its typical leaf for the blade shape).
    Scalar truss_count, min_petiole_length_m, max_petiole_length_m, leaf_variation;
    Scalar width_ratio, teeth_per_side, tooth_depth_ratio, lateral_asymmetry, midrib_fold_deg,
        droop_rad, cupping, color_variation, yellowing, senescence, hue_deg, value;
    // Drawn per plant over the leaves' material; absent: the generator's (scene/procedural).
    std::optional<Scalar> roughness, specular;
    Scalar flowers;  // drawn per plant and frame: flowers at free truss points
    int variants{};  // plants drawn once per run; each plant of a frame takes one (0: all unique)
    bool leaf_cards{};  // `leaves: cards`: alpha-textured cards (scene::LeafForm::kCards)
    bool stipules{};    // scene::LeafParams::stipules
    // `mesh`: every plant of the group is this file, not a generated plant (the generator's keys
    // are refused with it); on_plants fruit hang from its truss_points, given in the file's
    // coordinates (before scale and up_axis), none when the spec gives none.
    std::optional<SceneMeshFile> mesh;
    std::vector<Eigen::Vector3d> truss_points;
    FileLoc loc;

    // Truss points of each plant at the fewest: a mesh's, or kFruitPerTruss per truss.
    long LeastTrussPoints() const;
};

// An entry of `scene_meshes`: a mesh file placed once in the world, the same in every frame
// (greenhouse gutters, tables, substrate bags, a whole scene of many nodes).
struct SceneMeshSpec {
    SceneMeshFile mesh;
    Eigen::Isometry3d world_from_mesh = Eigen::Isometry3d::Identity();  // position, rotation_deg
    Category category = Category::kOther;
    bool separate_nodes{};  // `nodes: separate`: one instance per node of the file's root
    FileLoc loc;
};

// The colour camera's response (scene::ColorSensor); every value drawn per frame. The keys'
// defaults change nothing.
struct ColorSensorSpec {
    Scalar exposure_ev;      // gain 2^ev
    Scalar white_balance_k;  // the illuminant the camera corrects for
    Scalar vignetting, full_well_e, read_noise_e;
    Scalar aperture_mm, focus_distance_m;
    FileLoc loc;
};

// sensor.depth_noise's models, by the number that a frame draws (images[].draws records it).
inline constexpr const char* kDepthModelNames[] = {"none", "realsense", "active_stereo"};
inline constexpr double kRealSenseDepthModel = 1;
inline constexpr double kActiveStereoDepthModel = 2;

// sensor.stereo: the stereo model's settings (scene::StereoModel in frame.h).
struct StereoSpec {
    // One per StereoSettings() entry, in its order; absent: the camera's (max_range_m only).
    std::vector<std::optional<Scalar>> settings;
    bool invalid_band = true, occlusion = true;
};

struct SensorSpec {
    // `realsense`: the analytic stereo model of renderer/stereo_depth.h; `active_stereo`: the IR
    // pair rendered and matched (renderer/active_stereo.h); both need camera.preset. `none`:
    // ideal depth, as the paper rendered it. A choice draws one per frame.
    Scalar depth_model;  // an index into kDepthModelNames
    bool stereo_depth{};  // some frame may draw realsense or active_stereo
    StereoSpec stereo;
    // Where the depth image's pixels lie (only the stereo models have a choice: ideal depth is always
    // rendered on the colour grid).
    DepthAlignment depth_alignment{};
    std::optional<ColorSensorSpec> color;  // absent: the shaded colour as it is
    FileLoc loc, alignment_loc;
};

struct OutputSpec {
    std::string image_format;  // png | jpg
    int jpeg_quality{};
    bool ir_images{};  // active stereo's IR pair written to ir_left/ and ir_right/
    FileLoc ir_images_loc;
};

// How the colour image is rendered (the spec's `render`); the labels, depth and instance maps are the
// ray cast's at pixel centres whatever these are.
struct RenderQuality {
    // Subpixel rays along each side of an edge pixel, 1 to 4 (2: 2x2), their colours averaged in
    // linear light (renderer/antialias.h).
    int antialias = 1;
    // Ambient occlusion rays per pixel (0: none), cosine-weighted about the surface normal, each
    // reaching occlusion_radius_m (renderer/ray_caster.h).
    int occlusion_rays = 0;
    double occlusion_radius_m = 0.1;
};

struct SceneSpec {
    std::filesystem::path file;  // the spec's own path
    uint64_t seed{};
    int64_t frames{};
    CameraSpec camera;
    BackgroundSpec background;
    AmbientSpec ambient;
    std::vector<LightSpec> lights;
    std::vector<FruitSpec> fruit;
    std::vector<FoliageSpec> foliage;
    std::vector<SceneMeshSpec> scene_meshes;
    SensorSpec sensor;
    OutputSpec output;
    RenderQuality render;
    std::string source_yaml;  // the spec's text with includes resolved, for ResolvedSpecYaml
};

// Limits that protect a machine from a typo; each message names the key to change, the limit,
// and why it stands where it cannot be raised.
inline constexpr int kMaxFruitPerFrame = 2000;  // rejection placement is quadratic in the count
// annotations.json holds every frame and is assembled in memory at the end of a run.
inline constexpr int64_t kMaxFrames = 100'000'000;
inline constexpr int kMaxPlantsPerFrame = 200;
inline constexpr int kMaxVariants = 1000;  // per group: all are kept in memory

// A value put into a spec from outside it (a sweep point, docs/scene-spec.md "Sweeps"). `path`
// is a dotted key path into the spec's YAML, map keys and list indices (`lights.0.intensity`);
// the value replaces what the spec, or the spec it includes, has there, or adds the key. The
// result is validated like any spec, with errors inside the value reported at `loc`.
struct SpecOverride {
    std::string path;
    std::string value_yaml;
    FileLoc loc;  // where the override is written
};

// Parses and validates a spec; throws Error with "file:line:col: ..." on bad input.
SceneSpec LoadSceneSpec(const std::filesystem::path& path,
                        const std::vector<SpecOverride>& overrides = {});
// The same from text (tests, fuzzing); `name` stands for the file in messages and resolves
// relative mesh paths against its folder.
SceneSpec ParseSceneSpec(const std::string& yaml_text, const std::filesystem::path& name,
                         const std::vector<SpecOverride>& overrides = {});
// The spec as it produced a dataset: its YAML with the seed and frame count in force.
std::string ResolvedSpecYaml(const SceneSpec& spec);

}  // namespace berrysynth::scene
