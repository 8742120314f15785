#include "scene/sampler.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <span>

#include "scene/color.h"
#include "scene/orientation.h"
#include "scene/parallel.h"
#include "scene/procedural/strawberry.h"

namespace berrysynth::scene {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180;
constexpr int kPlacementTries = 200;
constexpr int kOrientationTries = 10000;
constexpr int kOcclusionRounds = 50;

Eigen::Vector3d SampleVec3(const Vec3Spec& v, Rng& rng) {
    const double x = v[0].Sample(rng);
    const double y = v[1].Sample(rng);
    return {x, y, v[2].Sample(rng)};
}

// The frame's stream, recording each per-frame value that it draws from a distribution.
struct FrameDraw {
    Rng& rng;
    std::vector<std::pair<std::string, double>>& draws;

    double operator()(const Scalar& s, const std::string& path) {
        const double value = s.Sample(rng);
        if (s.kind != Scalar::Kind::kConstant) draws.emplace_back(path, value);
        return value;
    }
    Eigen::Vector3d Vec3(const Vec3Spec& v, const std::string& path) {
        const double x = (*this)(v[0], path + ".0");
        const double y = (*this)(v[1], path + ".1");
        return {x, y, (*this)(v[2], path + ".2")};
    }
};

// The one draw of a spec's colour (ColorSpec), each drawn value recorded under `path` (its
// channels `path.0` ..., or `path.base.0` ... and `path.hue_deg` ... with an HSV jitter).
Eigen::Vector3f DrawColor(const ColorSpec& c, FrameDraw& draw, const std::string& path) {
    if (c.constant) return *c.constant;
    const Eigen::Vector3d srgb = draw.Vec3(c.srgb, c.hsv ? path + ".base" : path);
    if (!c.hsv) return SpecColorToLinear(srgb, std::nullopt);
    HsvJitter jitter;
    jitter.hue_deg = draw(c.hsv->hue_deg, path + ".hue_deg");
    jitter.saturation = draw(c.hsv->saturation, path + ".saturation");
    jitter.value = draw(c.hsv->value, path + ".value");
    return SpecColorToLinear(srgb, jitter);
}

Eigen::Isometry3d SampleCamera(const CameraSpec& c, FrameDraw& draw) {
    if (c.look_at) {
        const Eigen::Vector3d eye = draw.Vec3(c.look_at->eye, "camera.look_at.eye");
        const Eigen::Vector3d target = draw.Vec3(c.look_at->target, "camera.look_at.target");
        if ((target - eye).norm() < 1e-6) {
            ThrowAt(c.look_at->loc, "camera.look_at: eye and target coincide; move the eye away from the target");
        }
        return LookAt(eye, target, c.look_at->up);
    }
    const OrbitSpec& o = *c.orbit;
    const Eigen::Vector3d target = draw.Vec3(o.target, "camera.orbit.target");
    const double distance = draw(o.distance_m, "camera.orbit.distance_m");
    const double azimuth = draw(o.azimuth_deg, "camera.orbit.azimuth_deg") * kDegToRad;
    const double elevation = draw(o.elevation_deg, "camera.orbit.elevation_deg") * kDegToRad;
    const double roll = draw(o.roll_deg, "camera.orbit.roll_deg") * kDegToRad;
    const Eigen::Vector3d eye = target + distance * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                                                    std::cos(elevation) * std::sin(azimuth),
                                                                    std::sin(elevation));
    Eigen::Isometry3d world_from_camera = LookAt(eye, target, Eigen::Vector3d::UnitZ());
    world_from_camera.rotate(Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()));
    return world_from_camera;
}

Eigen::Vector3d SampleDirection(const OrientationSpec& o, Rng& rng) {
    switch (o.mode) {
        case OrientationSpec::Mode::kFixed: {
            const Eigen::Vector3d d = SampleVec3(o.direction, rng);
            if (d.norm() < 1e-9) ThrowAt(o.loc, "fruit[].direction must not be zero");
            return d.normalized();
        }
        case OrientationSpec::Mode::kUniform: {
            Eigen::Vector3d d;
            do {
                d = {rng.Normal(), rng.Normal(), rng.Normal()};
            } while (d.norm() < 1e-9);
            return d.normalized();
        }
        case OrientationSpec::Mode::kHanging: {
            const double tilt = std::min(std::abs(rng.Normal() * o.spread_deg.Sample(rng)), 180.0) * kDegToRad;
            const double around = rng.Uniform(0, 2 * std::numbers::pi);
            return {std::sin(tilt) * std::cos(around), std::sin(tilt) * std::sin(around), -std::cos(tilt)};
        }
    }
    return -Eigen::Vector3d::UnitZ();
}

// The world stem-to-tip direction, redrawn while its camera-frame azimuth and elevation fall in
// an excluded region (the paper's held-out orientations).
Eigen::Vector3d SampleAllowedDirection(const OrientationSpec& o, const Eigen::Matrix3d& camera_from_world, Rng& rng) {
    for (int i = 0; i < kOrientationTries; ++i) {
        const Eigen::Vector3d d = SampleDirection(o, rng);
        const Eigen::Vector3d v = camera_from_world * d;
        const double azimuth = AzimuthDeg(v), elevation = ElevationDeg(v);
        bool excluded = false;
        for (const OrientationRegion& r : o.exclude) excluded = excluded || r.Contains(azimuth, elevation);
        if (!excluded) return d;
    }
    ThrowAt(o.loc, "the exclude regions cover every orientation this distribution draws; shrink them");
}

// Salts the frame seed for the colour sensor's and the backdrop's draws.
constexpr uint64_t kLookSalt = 0x6c6f6f6b73616c74ULL;  // "looksalt"
// Salts the frame seed for the depth model's and the stereo settings' draws.
constexpr uint64_t kDepthSalt = 0x6465707468736c74ULL;  // "depthslt"
// Salts the frame seed for the camera intrinsics' draws.
constexpr uint64_t kLensSalt = 0x6c656e7373616c74ULL;  // "lenssalt"
// Salts the frame seed for which RealSense unit a frame takes, and the spec seed for each unit's
// calibration (camera.preset.units).
constexpr uint64_t kUnitSalt = 0x756e697473616c74ULL;  // "unitsalt"
// Salts the frame seed for the backdrop picture's crop, flips and jitter.
constexpr uint64_t kBackdropSalt = 0x6261636b64726f70ULL;  // "backdrop"
// Salts the frame seed for each instance's mesh choice and material: drawing them moves no fruit.
constexpr uint64_t kAppearanceSalt = 0x61707065617273ULL;  // "appears"
// Salts the frame seed for the environment panorama's draws.
constexpr uint64_t kEnvironmentSalt = 0x656e7669726f6e6dULL;  // "environm"
// Salts the frame seed for the ambient's and the lights' colours.
constexpr uint64_t kColorSalt = 0x636f6c6f7273616cULL;  // "colorsal"
// Salts the frame seed for the lights of entries with a count or a type to draw.
constexpr uint64_t kLightsSalt = 0x6c6967687473736cULL;  // "lightssl"
// Salts the frame seed for each peduncle's picking offset (fruit[].procedural.picking_offset_m).
constexpr uint64_t kPickingSalt = 0x7069636b696e6773ULL;  // "pickings"

ColorSensor SampleColorSensor(const ColorSensorSpec& c, FrameDraw& draw) {
    ColorSensor s;
    const double exposure = std::exp2(draw(c.exposure_ev, "sensor.color.exposure_ev"));
    s.gain_rgb = WhiteBalanceGains(draw(c.white_balance_k, "sensor.color.white_balance_k")) *
                 static_cast<float>(exposure);
    s.vignetting = static_cast<float>(draw(c.vignetting, "sensor.color.vignetting"));
    s.full_well_e = static_cast<float>(draw(c.full_well_e, "sensor.color.full_well_e"));
    s.read_noise_e = static_cast<float>(draw(c.read_noise_e, "sensor.color.read_noise_e"));
    s.aperture_m = static_cast<float>(draw(c.aperture_mm, "sensor.color.aperture_mm") / 1000);
    s.focus_distance_m = static_cast<float>(draw(c.focus_distance_m, "sensor.color.focus_distance_m"));
    return s;
}

const std::string& SampleName(const NameChoice& c, Rng& rng) {
    return c.names[static_cast<size_t>(c.index.Sample(rng))];
}

// The shape parameters that a spec may leave to DefaultStrawberry, in the order they draw in.
using BerryField = std::pair<std::optional<Scalar> ProceduralBerrySpec::*,
                             double StrawberryParams::*>;
constexpr BerryField kShapeFields[] = {
    {&ProceduralBerrySpec::length_to_width, &StrawberryParams::length_to_width},
    {&ProceduralBerrySpec::widest_point, &StrawberryParams::widest_point},
    {&ProceduralBerrySpec::tip_exponent, &StrawberryParams::tip_exponent},
    {&ProceduralBerrySpec::shoulder_exponent, &StrawberryParams::shoulder_exponent},
    {&ProceduralBerrySpec::shoulder_plateau, &StrawberryParams::shoulder_plateau},
    {&ProceduralBerrySpec::calyx_cavity, &StrawberryParams::calyx_cavity},
    {&ProceduralBerrySpec::neck_band, &StrawberryParams::neck_band},
    {&ProceduralBerrySpec::ellipticity, &StrawberryParams::ellipticity},
    {&ProceduralBerrySpec::lobe_amplitude, &StrawberryParams::lobe_amplitude},
    {&ProceduralBerrySpec::noise_amplitude, &StrawberryParams::noise_amplitude},
};
constexpr BerryField kLaterFields[] = {
    {&ProceduralBerrySpec::calyx_ratio, &StrawberryParams::calyx_ratio},
    {&ProceduralBerrySpec::peduncle_length_m, &StrawberryParams::peduncle_length_m},
    {&ProceduralBerrySpec::peduncle_radius_m, &StrawberryParams::peduncle_radius_m},
    {&ProceduralBerrySpec::roughness, &StrawberryParams::roughness},
    {&ProceduralBerrySpec::specular, &StrawberryParams::specular},
    {&ProceduralBerrySpec::notch, &StrawberryParams::notch},
    {&ProceduralBerrySpec::shoulder_tilt, &StrawberryParams::shoulder_tilt},
    {&ProceduralBerrySpec::tip_offset, &StrawberryParams::tip_offset},
    {&ProceduralBerrySpec::hue_deg, &StrawberryParams::hue_deg},
    {&ProceduralBerrySpec::saturation, &StrawberryParams::saturation},
    {&ProceduralBerrySpec::value, &StrawberryParams::value},
    {&ProceduralBerrySpec::achene_darkening, &StrawberryParams::achene_darkening},
};

// A left-out key keeps the default and draws nothing, so that specs without it keep their draws.
void SampleGiven(std::span<const BerryField> fields, const ProceduralBerrySpec& p, Rng& rng,
                 StrawberryParams& b) {
    for (const auto& [spec, params] : fields) {
        if (p.*spec) b.*params = (p.*spec)->Sample(rng);
    }
}

StrawberryParams SampleBerry(const ProceduralBerrySpec& p, Rng& rng) {
    StrawberryParams b = DefaultStrawberry(*ParseShape(SampleName(p.shape, rng)));
    b.width_m = p.width_m.Sample(rng);
    SampleGiven(kShapeFields, p, rng, b);
    b.ripeness = p.ripeness.Sample(rng);
    b.bend = p.bend.Sample(rng);
    b.achene_count = static_cast<int>(std::lround(p.achene_count.Sample(rng)));
    if (p.achene_insertion) {
        b.achene_insertion = *ParseAcheneInsertion(SampleName(*p.achene_insertion, rng));
    }
    if (p.sepal_count) b.sepal_count = static_cast<int>(std::lround(p.sepal_count->Sample(rng)));
    if (p.sepal_attitude) {
        b.sepal_attitude = *ParseSepalAttitude(SampleName(*p.sepal_attitude, rng));
    }
    SampleGiven(kLaterFields, p, rng, b);
    b.lod = p.lod.Sample(rng);
    if (!p.peduncle) b.peduncle_length_m = 0;
    b.calyx = p.calyx;
    b.seed = rng.NextU64();
    return b;
}

constexpr uint64_t kLaterLeafSalt = 0x6c6561666c617465ULL;  // "leaflate"

}  // namespace

PlantParams SamplePlant(const FoliageSpec& f, Rng& rng) {
    PlantParams p = DefaultPlant();
    p.leaf_count = static_cast<int>(std::lround(f.leaf_count.Sample(rng)));
    p.leaf.leaflet_length_m = static_cast<float>(f.leaflet_length_m.Sample(rng));
    p.lod = static_cast<float>(f.lod.Sample(rng));
    p.truss_count = static_cast<int>(std::lround(f.truss_count.Sample(rng)));
    p.min_petiole_length_m = static_cast<float>(f.min_petiole_length_m.Sample(rng));
    p.max_petiole_length_m = static_cast<float>(f.max_petiole_length_m.Sample(rng));
    p.leaf_variation = static_cast<float>(f.leaf_variation.Sample(rng));
    p.leaf.width_ratio = static_cast<float>(f.width_ratio.Sample(rng));
    p.leaf.teeth_per_side = static_cast<int>(std::lround(f.teeth_per_side.Sample(rng)));
    p.leaf.tooth_depth_ratio = static_cast<float>(f.tooth_depth_ratio.Sample(rng));
    p.leaf.lateral_asymmetry = static_cast<float>(f.lateral_asymmetry.Sample(rng));
    p.leaf.midrib_fold_deg = static_cast<float>(f.midrib_fold_deg.Sample(rng));
    p.leaf.droop_rad = static_cast<float>(f.droop_rad.Sample(rng));
    p.leaf.color_variation = static_cast<float>(f.color_variation.Sample(rng));
    p.leaf.yellowing = static_cast<float>(f.yellowing.Sample(rng));
    p.leaves = f.leaf_cards ? LeafForm::kCards : LeafForm::kGeometry;
    p.seed = rng.NextU64();
    // Keys added later draw from a stream of the plant's seed of their own, so that drawing them
    // moves none of the draws above.
    Rng later_rng(SplitMix64(p.seed ^ kLaterLeafSalt));
    p.leaf.cupping = static_cast<float>(f.cupping.Sample(later_rng));
    p.leaf.senescence = static_cast<float>(f.senescence.Sample(later_rng));
    p.leaf.hue_deg = static_cast<float>(f.hue_deg.Sample(later_rng));
    p.leaf.value = static_cast<float>(f.value.Sample(later_rng));
    p.leaf.stipules = f.stipules;
    return p;
}

namespace {

// With `variants` N > 0, instances take one of N parameter sets drawn from the spec seed alone,
// the same in every frame, so their meshes are generated once per run.
template <typename Params, typename Spec, typename Draw>
Params Variant(const Spec& s, uint64_t spec_seed, uint64_t group_tag, uint64_t v, Draw draw) {
    Rng variant_rng(SplitMix64(SplitMix64(spec_seed ^ group_tag) ^ v));
    return draw(s, variant_rng);
}

template <typename Params, typename Spec, typename Draw>
Params DrawVariant(const Spec& s, int variants, uint64_t spec_seed, uint64_t group_tag, Rng& rng, Draw draw) {
    if (variants == 0) return draw(s, rng);
    return Variant<Params>(s, spec_seed, group_tag, static_cast<uint64_t>(rng.UniformInt(variants)), draw);
}

constexpr uint64_t kPlantGroupTag = 0x1000;  // foliage group g draws with tag 0x1000 + g, fruit with g

struct PlacedFruit {
    const FruitSpec* spec = nullptr;
    Instance fruit;
    std::shared_ptr<const Asset> peduncle;
    Eigen::Vector3d centre{0, 0, 0};
    std::vector<Sphere> world_extent;  // the fruit's and its stalk's covering spheres, placed
    double stalk_m = 0;  // how far the stalk rises above the calyx
    int group_count = 0;  // fruit of its group in this frame, for the error message
    std::optional<size_t> site;  // on_plants: the truss point it hangs from (TrussSite index)
};

// A truss point of one of the frame's plants, in the world: a fruit or a flower holds it.
struct TrussSite {
    Eigen::Vector3d point;
    Eigen::Vector3d outward;  // horizontal, from its plant's crown (a flower faces up and out)
    size_t plant;             // index into the frame's plants
    bool taken = false;
};

// A flower at a truss point (category flower): not annotated, but fruit keep out of it.
struct PlacedFlower {
    Instance flower;
    std::vector<Sphere> world_extent;
};

struct PlacedPlant {
    Eigen::Isometry3d world_from_plant;
    Eigen::Isometry3d plant_from_world;  // for the placement test of every fruit candidate
    PlantAsset asset;
    MaterialOverride material;
    const FoliageSpec* spec = nullptr;
};

// A left-out key keeps the mesh's value and draws nothing.
std::optional<float> SampleGiven(const std::optional<Scalar>& s, Rng& rng) {
    if (!s) return std::nullopt;
    return static_cast<float>(s->Sample(rng));
}

// The steps of SampleFrame, in the order in which they draw from the frame's stream: the order
// is part of the output (reordering them changes every dataset).

// The depth model and the stereo settings, from a stream of the frame's seed of their own, so
// that drawing them moves no fruit.
std::optional<FrameDescription::StereoDepth> SampleStereoDepth(
    const SceneSpec& spec, const std::optional<RealSensePreset>& unit, FrameDescription& f) {
    Rng depth_rng(SplitMix64(f.seed ^ kDepthSalt));
    FrameDraw draw{depth_rng, f.draws};
    const double model = draw(spec.sensor.depth_model, "sensor.depth_noise");
    if (model != kRealSenseDepthModel && model != kActiveStereoDepthModel) return std::nullopt;
    const RealSensePreset& preset = *unit;
    const bool active = model == kActiveStereoDepthModel;
    FrameDescription::StereoDepth s{preset.camera, preset.depth, spec.sensor.depth_alignment, {}};
    s.active = active;
    s.model.max_range_m = preset.camera.max_range_m;
    const StereoSpec& stereo = spec.sensor.stereo;
    for (size_t i = 0; i < stereo.settings.size(); ++i) {
        const StereoSetting& setting = StereoSettings()[i];
        if (!(setting.models & (active ? kActiveStereo : kAnalyticStereo))) continue;
        if (const auto& value = stereo.settings[i]) {
            s.model.*setting.field = draw(*value, std::string("sensor.stereo.") + setting.key);
        }
    }
    s.model.invalid_band = stereo.invalid_band;
    s.model.occlusion = stereo.occlusion;
    s.ir_images = active && spec.output.ir_images;
    return s;
}

// The RealSense unit of the frame (camera.preset.units), from a stream of its own. Unit u of N
// is drawn from the spec seed and u alone, so all its frames share one calibration, as a real
// camera's do.
std::optional<RealSensePreset> SampleUnit(const SceneSpec& spec, FrameDescription& f) {
    const CameraSpec& c = spec.camera;
    if (!c.units) return c.realsense;
    Rng unit_rng(SplitMix64(f.seed ^ kUnitSalt));
    if (*c.units > 0) {
        const int u = unit_rng.UniformInt(*c.units);
        f.draws.emplace_back("camera.preset.unit", u);
        unit_rng = Rng(SplitMix64(spec.seed ^ kUnitSalt ^ SplitMix64(static_cast<uint64_t>(u))));
    }
    const RealSensePreset unit = DrawRealSenseUnit(*c.realsense, unit_rng);
    const CameraIntrinsics& k = unit.color;
    f.draws.insert(f.draws.end(), {{"camera.intrinsics.fx", k.fx},
                                   {"camera.intrinsics.fy", k.fy},
                                   {"camera.intrinsics.cx", k.cx},
                                   {"camera.intrinsics.cy", k.cy}});
    for (size_t i = 0; i < k.coeffs.size(); ++i) {
        if (k.coeffs[i] != 0) {
            f.draws.emplace_back("camera.intrinsics.distortion_coeffs." + std::to_string(i),
                                 k.coeffs[i]);
        }
    }
    for (int i = 0; i < 3; ++i) {
        f.draws.emplace_back("camera.preset.color_in_depth_m." + std::to_string(i),
                             unit.camera.color_in_depth_m[i]);
    }
    return unit;
}

// From a stream of their own, so that drawing them moves no fruit.
CameraIntrinsics SampleIntrinsics(const CameraSpec& c, FrameDescription& f) {
    CameraIntrinsics k = c.intrinsics;
    if (!c.drawn_intrinsics) return k;
    Rng lens_rng(SplitMix64(f.seed ^ kLensSalt));
    FrameDraw draw{lens_rng, f.draws};
    const IntrinsicsSpec& s = *c.drawn_intrinsics;
    k.fx = draw(s.fx, "camera.intrinsics.fx");
    k.fy = draw(s.fy, "camera.intrinsics.fy");
    k.cx = draw(s.cx, "camera.intrinsics.cx");
    k.cy = draw(s.cy, "camera.intrinsics.cy");
    for (size_t i = 0; i < s.coeffs.size(); ++i) {
        k.coeffs[i] = draw(s.coeffs[i], "camera.intrinsics.distortion_coeffs." + std::to_string(i));
    }
    return k;
}

void SampleCameraAndDepth(const SceneSpec& spec, FrameDraw& draw, FrameDescription& f) {
    const std::optional<RealSensePreset> unit = SampleUnit(spec, f);
    f.camera = unit ? unit->color : SampleIntrinsics(spec.camera, f);
    f.stereo_depth = SampleStereoDepth(spec, unit, f);
    f.world_from_camera = SampleCamera(spec.camera, draw);
}

// From a stream of their own, so that adding a panorama or drawing its rotation moves no fruit.
std::optional<FrameDescription::Environment> SampleEnvironment(const AmbientSpec& a, double ambient,
                                                               FrameDescription& f) {
    if (!a.environment) return std::nullopt;
    Rng environment_rng(SplitMix64(f.seed ^ kEnvironmentSalt));
    FrameDraw draw{environment_rng, f.draws};
    FrameDescription::Environment e;
    e.panorama = a.environment->panorama;
    e.rotation_rad = draw(a.environment->rotation_deg, "ambient.environment.rotation_deg") * kDegToRad;
    e.intensity = static_cast<float>(draw(a.environment->intensity, "ambient.environment.intensity"));
    e.ambient = static_cast<float>(ambient);
    return e;
}

// One light of entry `ls`, its draws recorded under `path`: colour from `color`, the rest from
// `draw`.
Light DrawLight(const LightSpec& ls, bool directional, FrameDraw& draw, FrameDraw& color,
                const std::string& path) {
    Light l;
    l.directional = directional;
    if (l.directional) {
        l.direction_world = draw.Vec3(ls.direction, path + ".direction");
        if (l.direction_world.norm() < 1e-9) ThrowAt(ls.loc, "a light's direction must not be zero");
        l.direction_world.normalize();
    } else {
        l.position_world = draw.Vec3(ls.position, path + ".position");
    }
    const double intensity = draw(ls.intensity, path + ".intensity");
    l.radiance = DrawColor(ls.color, color, path + ".color") * static_cast<float>(intensity);
    if (ls.temperature_k) {
        const double kelvin = draw(*ls.temperature_k, path + ".temperature_k");
        l.radiance = l.radiance.cwiseProduct(BlackBodyRgb(kelvin));
    }
    l.shadows = ls.shadows;
    return l;
}

// Salts the frame seed for background.color's draws.
constexpr uint64_t kSkySalt = 0x736b79636f6c6f72ULL;  // "skycolor"

void SampleLighting(const SceneSpec& spec, FrameDraw& draw, FrameDescription& f) {
    Rng sky_rng(SplitMix64(f.seed ^ kSkySalt));
    FrameDraw sky{sky_rng, f.draws};
    f.background = DrawColor(spec.background.color, sky, "background.color");
    // Colours draw from a stream of their own, so that drawing them moves no fruit.
    Rng color_rng(SplitMix64(f.seed ^ kColorSalt));
    FrameDraw color{color_rng, f.draws};
    const double ambient = draw(spec.ambient.intensity, "ambient.intensity");
    f.ambient_sky = DrawColor(spec.ambient.sky, color, "ambient.sky") * static_cast<float>(ambient);
    f.ambient_ground =
        DrawColor(spec.ambient.ground, color, "ambient.ground") * static_cast<float>(ambient);
    f.environment = SampleEnvironment(spec.ambient, ambient, f);
    // An entry of one light of one type draws from the frame's stream, as lights always did; one
    // with a count or a type to draw draws all of it from a stream of its own, so that drawing
    // them moves no fruit, and records its k-th light's draws as lights.N.k.*.
    Rng lights_rng(SplitMix64(f.seed ^ kLightsSalt));
    FrameDraw lights{lights_rng, f.draws};
    for (size_t i = 0; i < spec.lights.size(); ++i) {
        const LightSpec& ls = spec.lights[i];
        const std::string path = "lights." + std::to_string(i);
        const bool one = ls.count.kind == Scalar::Kind::kConstant && ls.count.a == 1 &&
                         ls.type.kind == Scalar::Kind::kConstant;
        if (one) {
            f.lights.push_back(DrawLight(ls, ls.type.a != kPointLight, draw, color, path));
            continue;
        }
        const long count = std::lround(lights(ls.count, path + ".count"));
        for (long k = 0; k < count; ++k) {
            const std::string each = path + "." + std::to_string(k);
            const bool directional = lights(ls.type, each + ".type") != kPointLight;
            f.lights.push_back(DrawLight(ls, directional, lights, color, each));
        }
    }
}

// The picture from the look stream: a folder by weight, then a file. Its augmentation from a
// stream of its own, so that adding it changes no frame's picture.
FrameDescription::BackgroundImage SampleBackdrop(const BackgroundSpec& b, FrameDraw& look,
                                                 FrameDescription& f) {
    const auto& folder = b.images[static_cast<size_t>(look(b.folder, "background.images"))];
    const size_t pick = static_cast<size_t>(look.rng.UniformInt(static_cast<int>(folder.size())));
    FrameDescription::BackgroundImage image;
    image.file = folder[pick];
    image.loc = b.images_loc;
    Rng rng(SplitMix64(f.seed ^ kBackdropSalt));
    FrameDraw draw{rng, f.draws};
    image.crop_scale = draw(b.crop_scale, "background.crop_scale");
    image.crop_x = draw(b.crop_x, "background.crop_x");
    image.crop_y = draw(b.crop_y, "background.crop_y");
    image.flip_horizontal = draw(b.flip_horizontal, "background.flip_horizontal") != 0;
    image.flip_vertical = draw(b.flip_vertical, "background.flip_vertical") != 0;
    image.brightness = draw(b.brightness, "background.jitter.brightness");
    image.contrast = draw(b.contrast, "background.jitter.contrast");
    image.saturation = draw(b.saturation, "background.jitter.saturation");
    image.hue_deg = draw(b.hue_deg, "background.jitter.hue_deg");
    return image;
}

// From a stream of their own, so that adding a colour sensor or backdrop images to a spec moves
// no fruit; set before any occlusion measurement renders the frame.
void SampleLook(const SceneSpec& spec, FrameDescription& f) {
    Rng look_rng(SplitMix64(f.seed ^ kLookSalt));
    FrameDraw look{look_rng, f.draws};
    if (spec.sensor.color) f.color_sensor = SampleColorSensor(*spec.sensor.color, look);
    f.quality = spec.render;
    if (!spec.background.images.empty()) f.background_image = SampleBackdrop(spec.background, look, f);
}

// Plants are drawn before fruit so that fruit can be kept out of their leaves.
std::vector<PlacedPlant> PlacePlants(const SceneSpec& spec, const AssetLibrary& assets, FrameDraw& draw,
                                     Rng& appearance_rng) {
    Rng& rng = draw.rng;
    std::vector<PlacedPlant> plants;
    for (size_t g = 0; g < spec.foliage.size(); ++g) {
        const FoliageSpec& fs = spec.foliage[g];
        const int count = static_cast<int>(std::lround(draw(fs.count, "foliage." + std::to_string(g) + ".count")));
        for (int k = 0; k < count; ++k) {
            // A mesh plant draws no parameters: its draws are those of its pose.
            const PlantAsset asset = fs.mesh ? assets.MeshPlant(g)
                                             : assets.Plant(DrawVariant<PlantParams>(fs, fs.variants, spec.seed,
                                                                                     kPlantGroupTag + g, rng, SamplePlant));
            PlacedPlant p{Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(), asset, {}, &fs};
            p.world_from_plant.translation() = SampleVec3(fs.position, rng);
            p.world_from_plant.rotate(
                Eigen::AngleAxisd(fs.yaw_deg.Sample(rng) * kDegToRad, Eigen::Vector3d::UnitZ()));
            p.plant_from_world = p.world_from_plant.inverse();
            p.material.roughness = SampleGiven(fs.roughness, appearance_rng);
            p.material.specular = SampleGiven(fs.specular, appearance_rng);
            plants.push_back(std::move(p));
        }
    }
    return plants;
}

// The asset's covering spheres (Asset::extent) placed in the world, appended to `out`.
void AppendPlaced(const Asset& asset, const Eigen::Isometry3d& world_from_object, std::vector<Sphere>& out) {
    const Eigen::Isometry3f placed = world_from_object.cast<float>();
    for (const Sphere& s : asset.extent) out.push_back({placed * s.centre, s.radius_m});
}

std::vector<TrussSite> TrussSites(const std::vector<PlacedPlant>& plants) {
    std::vector<TrussSite> sites;
    for (size_t i = 0; i < plants.size(); ++i) {
        const PlacedPlant& p = plants[i];
        for (const Eigen::Vector3f& q : p.asset.truss_points) {
            // A mesh plant's point above its crown has no outward: the plant's +X stands in.
            const Eigen::Vector3d flat(q.x(), q.y(), 0);
            const Eigen::Vector3d outward = p.world_from_plant.linear() *
                                            (flat.norm() > 1e-9 ? flat.normalized() : Eigen::Vector3d::UnitX());
            sites.push_back({p.world_from_plant * q.cast<double>(), outward, i});
        }
    }
    return sites;
}

// Salts the frame seed for the flowers: their number per plant, truss points, poses and variants.
constexpr uint64_t kFlowerSalt = 0x666c6f7765727373ULL;  // "flowerss"

// Each plant's flowers (foliage[].flowers, drawn per plant) take free truss points of their own
// plant, facing up and tilted outward by up to 50 degrees, spun at random. From a stream of
// their own: with no flowers nothing else moves. The count is seen in images[].instances.
std::vector<PlacedFlower> PlaceFlowers(const AssetLibrary& assets,
                                       const std::vector<PlacedPlant>& plants, uint64_t frame_seed,
                                       std::vector<TrussSite>& sites) {
    std::vector<PlacedFlower> flowers;
    if (assets.Flowers().empty()) return flowers;
    Rng rng(SplitMix64(frame_seed ^ kFlowerSalt));
    for (size_t i = 0; i < plants.size(); ++i) {
        const long count = std::lround(plants[i].spec->flowers.Sample(rng));
        std::vector<size_t> free;
        for (size_t s = 0; s < sites.size(); ++s) {
            if (sites[s].plant == i && !sites[s].taken) free.push_back(s);
        }
        BERRYSYNTH_CHECK(static_cast<long>(free.size()) >= count);  // the spec loader's bound
        for (long k = 0; k < count; ++k) {
            const size_t pick = static_cast<size_t>(rng.UniformInt(static_cast<int>(free.size() - k)));
            std::swap(free[pick], free[free.size() - 1 - k]);
            TrussSite& site = sites[free[free.size() - 1 - k]];
            site.taken = true;
            const double tilt = rng.Uniform(0, 50) * kDegToRad;
            const Eigen::Vector3d facing = std::cos(tilt) * Eigen::Vector3d::UnitZ() + std::sin(tilt) * site.outward;
            PlacedFlower pf;
            pf.flower.asset = assets.Flowers()[static_cast<size_t>(rng.UniformInt(kFlowerVariants))];
            pf.flower.category = Category::kFlower;
            pf.flower.world_from_object.linear() =
                Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), facing).toRotationMatrix() *
                Eigen::AngleAxisd(rng.Uniform(0, 2 * std::numbers::pi), Eigen::Vector3d::UnitZ()).toRotationMatrix();
            pf.flower.world_from_object.translation() = site.point;
            AppendPlaced(*pf.flower.asset, pf.flower.world_from_object, pf.world_extent);
            flowers.push_back(std::move(pf));
        }
    }
    return flowers;
}

// Rejection sampling on each fruit's full extent (its covering spheres, stalk included): bodies
// never interpenetrate each other, flowers or leaves (PlantAsset::occupied: not the trusses),
// whatever their length. A stalk that hangs from a truss point touches its plant there, so only
// its body is kept out of the leaves, and out of the ground plane (`ground_z`, when the frame
// has one).
class FruitPlacer {
  public:
    FruitPlacer(const std::vector<PlacedPlant>& plants, std::vector<TrussSite>& sites,
                const std::vector<PlacedFlower>& flowers, const std::vector<SceneMeshAsset>& scene_meshes,
                std::optional<double> ground_z, const Eigen::Matrix3d& camera_from_world, Rng& rng, Rng& appearance_rng)
        : plants_(plants), sites_(sites), flowers_(flowers), scene_meshes_(scene_meshes), ground_z_(ground_z),
          camera_from_world_(camera_from_world), rng_(rng), appearance_rng_(appearance_rng) {
        for (const SceneMeshAsset& m : scene_meshes) mesh_from_world_.push_back(m.world_from_mesh.inverse().cast<float>());
    }

    // Draws each group's fruit: its asset, then its pose.
    void AddGroups(const SceneSpec& spec, const AssetLibrary& assets, FrameDraw& draw) {
        for (size_t g = 0; g < spec.fruit.size(); ++g) {
            const FruitSpec& fs = spec.fruit[g];
            const int count = static_cast<int>(std::lround(draw(fs.count, "fruit." + std::to_string(g) + ".count")));
            for (int k = 0; k < count; ++k) {
                fruit.push_back(DrawFruit(spec, assets, g, count));
                Place(fruit.size() - 1);
            }
        }
    }

    // Draws fruit k's pose until it is free; an on_plants fruit takes a free truss point of its
    // own (giving back the one it held when it is placed again).
    void Place(size_t k) {
        PlacedFruit& pf = fruit[k];
        const FruitSpec& fs = *pf.spec;
        std::vector<size_t> free;
        if (fs.on_plants) {
            if (pf.site) sites_[*pf.site].taken = false;
            for (size_t s = 0; s < sites_.size(); ++s) {
                if (!sites_[s].taken) free.push_back(s);
            }
            BERRYSYNTH_CHECK(!free.empty());  // the spec loader's bound
        }
        for (int tries = 0;; ++tries) {
            if (tries == kPlacementTries) {
                ThrowAt(fs.loc, "cannot place " + std::to_string(pf.group_count) +
                                    " fruit of this group without overlap (with each other, flowers or plants, and for on_plants fruit the ground) in " +
                                    std::to_string(kPlacementTries) +
                                    " tries; widen fruit[].position or lower fruit[].count or foliage[].count");
            }
            if (fs.on_plants) {
                pf.site = free[Pick(free.size())];
                Hang(pf, Rotation(SampleAllowedDirection(fs.orientation, camera_from_world_, rng_),
                                  fs.spin_deg.Sample(rng_) * kDegToRad));
            } else {
                pf.centre = SampleVec3(fs.position, rng_);
                const Eigen::Vector3d direction = SampleAllowedDirection(fs.orientation, camera_from_world_, rng_);
                Pose(pf, Rotation(direction, fs.spin_deg.Sample(rng_) * kDegToRad));
            }
            if (Free(k)) break;
        }
        if (pf.site) sites_[*pf.site].taken = true;
    }

    std::vector<PlacedFruit> fruit;

  private:
    PlacedFruit DrawFruit(const SceneSpec& spec, const AssetLibrary& assets, size_t g, int count) {
        const FruitSpec& fs = spec.fruit[g];
        PlacedFruit pf;
        pf.spec = &fs;
        pf.group_count = count;
        if (fs.procedural) {
            const StrawberryParams params = DrawVariant<StrawberryParams>(
                *fs.procedural, fs.procedural->variants, spec.seed, g, rng_, SampleBerry);
            const ProceduralFruit berry = assets.Procedural(params);
            pf.fruit.asset = berry.fruit;
            pf.peduncle = berry.peduncle;
        } else {
            // One mesh draws nothing, so that the group's draws are those of a plain `mesh`.
            const auto& meshes = assets.MeshFruit(g);
            const size_t pick = meshes.size() == 1 ? 0 : static_cast<size_t>(fs.mesh_index.Sample(appearance_rng_));
            pf.fruit.asset = meshes[pick];
        }
        if (fs.material) {
            MaterialOverride& m = pf.fruit.material;
            // Colours record their drawn channels under the key's name (color.0, tint.hue_deg).
            FrameDraw draw{appearance_rng_, pf.fruit.numbers};
            if (fs.material->color) m.color = DrawColor(*fs.material->color, draw, "color");
            m.tint = DrawColor(fs.material->tint, draw, "tint");
            m.roughness = SampleGiven(fs.material->roughness, appearance_rng_);
            m.specular = SampleGiven(fs.material->specular, appearance_rng_);
            if (m.roughness) pf.fruit.numbers.emplace_back("roughness", *m.roughness);
            if (m.specular) pf.fruit.numbers.emplace_back("specular", *m.specular);
        }
        // Drawn after the rest of the appearance, and only when given, so that specs without it
        // keep their draws.
        const std::optional<Scalar>* translucency = fs.procedural ? &fs.procedural->translucency
                                                    : fs.material   ? &fs.material->translucency
                                                                    : nullptr;
        if (const std::optional<float> t = translucency ? SampleGiven(*translucency, appearance_rng_) : std::nullopt) {
            pf.fruit.material.translucency = *t;
            pf.fruit.numbers.emplace_back("translucency", *t);
        }
        if (pf.peduncle) {
            const double stem_z = pf.fruit.asset->axis->stem.z();
            for (const Eigen::Vector3f& v : pf.peduncle->mesh.positions) {
                pf.stalk_m = std::max(pf.stalk_m, stem_z - v.z());
            }
        }
        return pf;
    }

    // The fruit turned by `r` about its centre.
    static void Pose(PlacedFruit& pf, const Eigen::Matrix3d& r) {
        pf.fruit.world_from_object.linear() = r;
        pf.fruit.world_from_object.translation() = pf.centre;
        PlaceExtent(pf);
    }

    // The top of the fruit's stalk (its calyx without one) at its truss point, the fruit turned
    // by `r`. Where that puts its body into the ground it rests tilted instead (reference/
    // strawberry.md 1.6): turned about the truss point in 10-degree steps, its axis towards the
    // point's outward direction, until the body clears the ground or the axis would rise above
    // horizontal (its tip above its calyx); Free() refuses it if that is not enough.
    void Hang(PlacedFruit& pf, Eigen::Matrix3d r) {
        const TrussSite& site = sites_[*pf.site];
        const Eigen::Vector3d stem = pf.fruit.asset->axis->stem.cast<double>();
        Eigen::Vector3d axis = (r * Eigen::Vector3d::UnitZ()).cross(site.outward);
        if (axis.norm() < 1e-6) axis = site.outward.cross(Eigen::Vector3d::UnitZ());
        const Eigen::Matrix3d step = Eigen::AngleAxisd(10 * kDegToRad, axis.normalized()).toRotationMatrix();
        for (;;) {
            pf.centre = site.point - r * (stem - pf.stalk_m * Eigen::Vector3d::UnitZ());
            Pose(pf, r);
            if (AboveGround(pf) || (step * r * Eigen::Vector3d::UnitZ()).z() > 0) return;
            r = step * r;
        }
    }

    // The fruit's body (not its stalk: the first spheres of world_extent) clears the ground.
    bool AboveGround(const PlacedFruit& pf) const {
        if (!ground_z_) return true;
        for (size_t i = 0; i < pf.fruit.asset->extent.size(); ++i) {
            const Sphere& s = pf.world_extent[i];
            if (s.centre.z() - s.radius_m < *ground_z_) return false;
        }
        return true;
    }

    static void PlaceExtent(PlacedFruit& pf) {
        pf.world_extent.clear();
        for (const auto& asset : {pf.fruit.asset, pf.peduncle}) {
            if (asset) AppendPlaced(*asset, pf.fruit.world_from_object, pf.world_extent);
        }
    }

    static bool Overlap(const std::vector<Sphere>& a, const std::vector<Sphere>& b) {
        for (const Sphere& s : a) {
            for (const Sphere& t : b) {
                if ((s.centre - t.centre).norm() < s.radius_m + t.radius_m) return true;
            }
        }
        return false;
    }

    bool Free(size_t k) const {
        const PlacedFruit& pf = fruit[k];
        for (size_t j = 0; j < fruit.size(); ++j) {
            if (j != k && Overlap(pf.world_extent, fruit[j].world_extent)) return false;
        }
        for (const PlacedFlower& flower : flowers_) {
            if (Overlap(pf.world_extent, flower.world_extent)) return false;
        }
        if (pf.spec->on_plants && !AboveGround(pf)) return false;
        // The body's spheres come first in world_extent; a hanging fruit's stalk is left out.
        const size_t kept = pf.spec->on_plants ? pf.fruit.asset->extent.size() : pf.world_extent.size();
        for (const PlacedPlant& p : plants_) {
            const Eigen::Isometry3f plant_from_world = p.plant_from_world.cast<float>();
            for (size_t i = 0; i < kept; ++i) {
                const Sphere& s = pf.world_extent[i];
                if (p.asset.occupied->IntersectsSphere(plant_from_world * s.centre, s.radius_m)) return false;
            }
        }
        // Stalk included: nothing holds a fruit up against a scene mesh.
        for (size_t m = 0; m < scene_meshes_.size(); ++m) {
            for (const Sphere& s : pf.world_extent) {
                if (scene_meshes_[m].occupied->IntersectsSphere(mesh_from_world_[m] * s.centre, s.radius_m)) return false;
            }
        }
        return true;
    }

    size_t Pick(size_t n) { return static_cast<size_t>(rng_.UniformInt(static_cast<int>(n))); }

    // Model +Z goes to `direction`; the spin turns the fruit about its own axis first.
    static Eigen::Matrix3d Rotation(const Eigen::Vector3d& direction, double spin_rad) {
        return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), direction).toRotationMatrix() *
               Eigen::AngleAxisd(spin_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    }

    const std::vector<PlacedPlant>& plants_;
    std::vector<TrussSite>& sites_;
    const std::vector<PlacedFlower>& flowers_;
    const std::vector<SceneMeshAsset>& scene_meshes_;
    std::vector<Eigen::Isometry3f> mesh_from_world_;  // of each scene mesh
    const std::optional<double> ground_z_;
    const Eigen::Matrix3d camera_from_world_;
    Rng& rng_;
    Rng& appearance_rng_;
};

// Salts the frame seed for the ground's surface (background.ground.material).
constexpr uint64_t kGroundSalt = 0x67726f756e64736cULL;  // "groundsl"

// The frame's ground plane (no asset without one): its surface, and its colour when that is
// drawn (the plane is white then, tinted), from a stream of their own, so that drawing them
// moves no fruit; the surface recorded as the material's number (GroundKind's).
Instance SampleGround(const SceneSpec& spec, const AssetLibrary& assets, FrameDescription& f) {
    Instance g;
    const auto& grounds = assets.Grounds();
    if (grounds.empty()) return g;
    Rng rng(SplitMix64(f.seed ^ kGroundSalt));
    FrameDraw draw{rng, f.draws};
    const BackgroundSpec& b = spec.background;
    const auto kind = static_cast<GroundKind>(draw(b.ground, "background.ground.material"));
    const auto it = std::find_if(grounds.begin(), grounds.end(),
                                 [&](const auto& s) { return s.first == kind; });
    BERRYSYNTH_CHECK(it != grounds.end());
    g.asset = it->second;
    if (b.ground_color && !b.ground_color->constant) {
        g.material.tint = DrawColor(*b.ground_color, draw, "background.ground.color");
    }
    g.world_from_object.translation() = Eigen::Vector3d(0, 0, b.ground_height_m);
    g.category = Category::kGround;
    return g;
}

// Fruit first (ids 1..n, in spec order), then their stalks, the plants, flowers, the ground, the
// scene meshes (in AssetLibrary::SceneMeshes' order). The stalks'
// picking offsets come from a stream of their own, drawn alike each time the frame's instances
// are assembled again (occlusion targets re-place fruit, not their count).
void AssembleInstances(std::vector<PlacedFruit>& fruit, const std::vector<PlacedPlant>& plants,
                       const std::vector<PlacedFlower>& flowers, const Instance& ground,
                       const std::vector<SceneMeshAsset>& scene_meshes, FrameDescription& f) {
    f.instances.clear();
    uint16_t next_id = 1;
    for (PlacedFruit& pf : fruit) {
        pf.fruit.instance_id = next_id++;
        pf.fruit.category = Category::kFruit;
        f.instances.push_back(pf.fruit);
    }
    Rng picking(SplitMix64(f.seed ^ kPickingSalt));
    for (const PlacedFruit& pf : fruit) {
        if (!pf.peduncle) continue;
        Instance stalk = pf.fruit;
        stalk.asset = pf.peduncle;
        stalk.category = Category::kPeduncle;
        stalk.numbers.clear();  // the fruit's record
        stalk.material.translucency = 0;  // the berry's flesh; the stalk stays opaque
        stalk.fruit_instance_id = pf.fruit.instance_id;
        stalk.picking_offset_m = pf.spec->procedural->picking_offset_m.Sample(picking);
        stalk.instance_id = next_id++;
        f.instances.push_back(stalk);
    }
    for (const PlacedPlant& p : plants) {
        Instance leaves;
        leaves.asset = p.asset.mesh;
        leaves.world_from_object = p.world_from_plant;
        leaves.instance_id = next_id++;
        leaves.category = Category::kPlant;
        leaves.material = p.material;
        f.instances.push_back(leaves);
    }
    for (const PlacedFlower& flower : flowers) {
        f.instances.push_back(flower.flower);
        f.instances.back().instance_id = next_id++;
    }
    if (ground.asset) {
        f.instances.push_back(ground);
        f.instances.back().instance_id = next_id++;
    }
    for (const SceneMeshAsset& m : scene_meshes) {
        Instance placed;
        placed.asset = m.mesh;
        placed.world_from_object = m.world_from_mesh;
        placed.category = m.category;
        placed.instance_id = next_id++;
        f.instances.push_back(placed);
    }
}

// Occlusion targets: fruit whose hidden share falls outside their group's range are drawn again,
// then the frame is measured again, since moving one fruit changes what it hides.
void MeetOcclusionTargets(FruitPlacer& placer, const std::vector<PlacedPlant>& plants,
                          const std::vector<PlacedFlower>& flowers, const Instance& ground,
                          const std::vector<SceneMeshAsset>& scene_meshes, const FruitVisibility& visibility,
                          FrameDescription& f) {
    BERRYSYNTH_CHECK(visibility);
    std::vector<PlacedFruit>& fruit = placer.fruit;
    for (int round = 0;; ++round) {
        const std::vector<double> visible = visibility(f);
        BERRYSYNTH_CHECK(visible.size() == fruit.size());
        std::vector<size_t> outside;
        for (size_t k = 0; k < fruit.size(); ++k) {
            const auto& range = fruit[k].spec->occlusion;
            if (range && (1 - visible[k] < range->min || 1 - visible[k] > range->max)) outside.push_back(k);
        }
        if (outside.empty()) return;
        if (round == kOcclusionRounds) {
            const OcclusionRange& range = *fruit[outside.front()].spec->occlusion;
            ThrowAt(range.loc, "frame " + std::to_string(f.frame_index) + ": " + std::to_string(outside.size()) +
                                   " fruit stay outside occlusion [" + FormatNumber(range.min) + ", " +
                                   FormatNumber(range.max) + "] after " + std::to_string(kOcclusionRounds) +
                                   " re-placements; widen the range, or move the fruit or the occluders so such occlusion is common");
        }
        for (size_t k : outside) placer.Place(k);
        AssembleInstances(fruit, plants, flowers, ground, scene_meshes, f);
    }
}

}  // namespace

std::span<const StereoSetting> StereoSettings() {
    static constexpr StereoSetting kSettings[] = {
        {"subpixel_px", &StereoModel::subpixel_px, kAnalyticStereo},
        {"disparity_step_px", &StereoModel::disparity_step_px, kAnalyticStereo},
        {"disparity_shift_px", &StereoModel::disparity_shift_px, kBothStereo},
        {"max_range_m", &StereoModel::max_range_m, kBothStereo},
        {"lr_tolerance_px", &StereoModel::lr_tolerance_px, kAnalyticStereo},
        {"edge_threshold_px", &StereoModel::edge_threshold_px, kAnalyticStereo},
        {"edge_dropout_probability", &StereoModel::edge_dropout_probability, kAnalyticStereo},
        {"flying_pixel_probability", &StereoModel::flying_pixel_probability, kAnalyticStereo},
        {"speckle_dropout_probability", &StereoModel::speckle_dropout_probability, kAnalyticStereo},
        {"dark_luma", &StereoModel::dark_luma, kAnalyticStereo},
        {"dark_dropout_probability", &StereoModel::dark_dropout_probability, kAnalyticStereo},
        {"dark_subpixel_factor", &StereoModel::dark_subpixel_factor, kAnalyticStereo},
        {"specular_luma", &StereoModel::specular_luma, kAnalyticStereo},
        {"specular_dropout_probability", &StereoModel::specular_dropout_probability, kAnalyticStereo},
        {"specular_subpixel_factor", &StereoModel::specular_subpixel_factor, kAnalyticStereo},
        {"emitter_power", &StereoModel::emitter_power, kActiveStereo},
        {"emitter_offset_x_m", &StereoModel::emitter_offset_x_m, kActiveStereo},
        {"emitter_offset_y_m", &StereoModel::emitter_offset_y_m, kActiveStereo},
        {"emitter_tilt_x_deg", &StereoModel::emitter_tilt_x_deg, kActiveStereo},
        {"emitter_tilt_y_deg", &StereoModel::emitter_tilt_y_deg, kActiveStereo},
        {"pattern_seed", &StereoModel::pattern_seed, kActiveStereo},
        {"ir_exposure", &StereoModel::ir_exposure, kActiveStereo},
        {"ir_full_well_e", &StereoModel::ir_full_well_e, kActiveStereo},
        {"ir_read_noise_e", &StereoModel::ir_read_noise_e, kActiveStereo},
        {"speckle_contrast", &StereoModel::speckle_contrast, kActiveStereo},
        {"block_size_px", &StereoModel::block_size_px, kActiveStereo},
        {"second_peak_threshold", &StereoModel::second_peak_threshold, kActiveStereo},
        {"texture_difference_threshold", &StereoModel::texture_difference_threshold, kActiveStereo},
        {"texture_count_threshold", &StereoModel::texture_count_threshold, kActiveStereo},
        {"score_threshold", &StereoModel::score_threshold, kActiveStereo},
        {"lr_agree_threshold", &StereoModel::lr_agree_threshold, kActiveStereo},
    };
    return kSettings;
}

Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                         const Eigen::Vector3d& up) {
    const Eigen::Vector3d z = (target - eye).normalized();
    Eigen::Vector3d x = z.cross(up);
    if (x.norm() < 1e-9) x = z.cross(Eigen::Vector3d::UnitX());  // looking along `up`
    x.normalize();
    Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
    world_from_camera.linear().col(0) = x;
    world_from_camera.linear().col(1) = z.cross(x);
    world_from_camera.linear().col(2) = z;
    world_from_camera.translation() = eye;
    return world_from_camera;
}

FrameDescription SampleFrame(const SceneSpec& spec, const AssetLibrary& assets, int64_t frame_index,
                             const FruitVisibility& visibility) {
    FrameDescription f;
    f.frame_index = frame_index;
    f.seed = FrameSeed(spec.seed, frame_index);
    Rng rng(f.seed);
    FrameDraw draw{rng, f.draws};
    SampleCameraAndDepth(spec, draw, f);
    SampleLighting(spec, draw, f);
    SampleLook(spec, f);
    Rng appearance_rng(SplitMix64(f.seed ^ kAppearanceSalt));
    const std::vector<PlacedPlant> plants = PlacePlants(spec, assets, draw, appearance_rng);
    std::vector<TrussSite> sites = TrussSites(plants);
    const std::vector<PlacedFlower> flowers = PlaceFlowers(assets, plants, f.seed, sites);
    const std::optional<double> ground_z =
        assets.Grounds().empty() ? std::nullopt : std::optional(spec.background.ground_height_m);
    FruitPlacer placer(plants, sites, flowers, assets.SceneMeshes(), ground_z,
                       f.world_from_camera.linear().transpose(), rng, appearance_rng);
    placer.AddGroups(spec, assets, draw);
    const Instance ground = SampleGround(spec, assets, f);
    AssembleInstances(placer.fruit, plants, flowers, ground, assets.SceneMeshes(), f);
    if (NeedsVisibility(spec)) MeetOcclusionTargets(placer, plants, flowers, ground, assets.SceneMeshes(), visibility, f);
    return f;
}

bool NeedsVisibility(const SceneSpec& spec) {
    return std::any_of(spec.fruit.begin(), spec.fruit.end(), [](const FruitSpec& f) { return f.occlusion.has_value(); });
}

std::vector<std::shared_ptr<const Asset>> GenerateVariants(const SceneSpec& spec, const AssetLibrary& assets, int threads) {
    // Each job fills its own slot, so the result's order does not depend on the threads.
    std::vector<std::function<std::vector<std::shared_ptr<const Asset>>()>> jobs;
    for (size_t g = 0; g < spec.fruit.size(); ++g) {
        const auto& p = spec.fruit[g].procedural;
        for (int v = 0; p && v < p->variants; ++v) {
            jobs.push_back([&, g, v] {
                const ProceduralFruit f = assets.Procedural(Variant<StrawberryParams>(*p, spec.seed, g, v, SampleBerry));
                std::vector<std::shared_ptr<const Asset>> made{f.fruit};
                if (f.peduncle) made.push_back(f.peduncle);
                return made;
            });
        }
    }
    for (size_t g = 0; g < spec.foliage.size(); ++g) {
        const FoliageSpec& f = spec.foliage[g];
        for (int v = 0; !f.mesh && v < f.variants; ++v) {
            jobs.push_back([&, g, v] {
                return std::vector<std::shared_ptr<const Asset>>{assets.Plant(Variant<PlantParams>(f, spec.seed, kPlantGroupTag + g, v, SamplePlant)).mesh};
            });
        }
    }
    std::vector<std::vector<std::shared_ptr<const Asset>>> made(jobs.size());
    ParallelFor(jobs.size(), threads, [&](size_t j) { made[j] = jobs[j](); });
    std::vector<std::shared_ptr<const Asset>> out;
    for (auto& m : made) out.insert(out.end(), m.begin(), m.end());
    for (size_t g = 0; g < spec.fruit.size(); ++g) {
        for (const auto& mesh : assets.MeshFruit(g)) out.push_back(mesh);
    }
    for (const auto& ground : assets.Grounds()) out.push_back(ground.second);
    for (size_t g = 0; g < spec.foliage.size(); ++g) {
        if (spec.foliage[g].mesh) out.push_back(assets.MeshPlant(g).mesh);
    }
    for (const SceneMeshAsset& m : assets.SceneMeshes()) out.push_back(m.mesh);
    return out;
}

}  // namespace berrysynth::scene
