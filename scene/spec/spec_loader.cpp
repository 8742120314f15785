// The only reader of YAML scene specs. Every value is checked here, at load time, with the
// location it came from, so that nothing after this file ever sees an invalid spec.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "scene/color.h"
#include "scene/frame.h"
#include "scene/spec/scene_spec.h"
#include "scene/spec/sweep_spec.h"

namespace berrysynth::scene {
namespace {

int EditDistance(const std::string& a, const std::string& b) {
    std::vector<int> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
    for (size_t i = 1; i <= a.size(); ++i) {
        int diagonal = row[0];
        row[0] = static_cast<int>(i);
        for (size_t j = 1; j <= b.size(); ++j) {
            const int up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
            diagonal = up;
        }
    }
    return row[b.size()];
}

std::string Closest(const std::string& key, const std::vector<std::string>& allowed) {
    std::string best;
    int best_distance = 1 << 30;
    for (const std::string& candidate : allowed) {
        const int d = EditDistance(key, candidate);
        if (d < best_distance) best_distance = d, best = candidate;
    }
    return best_distance <= std::max<int>(2, key.size() / 3) ? best : "";
}

std::string JoinKeys(const std::vector<std::string>& keys) {
    std::string out;
    for (const std::string& k : keys) out += (out.empty() ? "" : ", ") + k;
    return out;
}

// The vector when all three components are constants: checks on it need no sampling and run at
// load time, before render creates the output folder.
std::optional<Eigen::Vector3d> ConstantVector(const Vec3Spec& v) {
    for (const Scalar& s : v) {
        if (s.Lowest() != s.Highest()) return std::nullopt;
    }
    return Eigen::Vector3d(v[0].Lowest(), v[1].Lowest(), v[2].Lowest());
}

bool IsConstantZero(const Vec3Spec& v) {
    const auto c = ConstantVector(v);
    return c && c->norm() < 1e-9;
}

std::string FruitLimit(const std::string& what) {
    return what + " the limit of " + std::to_string(kMaxFruitPerFrame) +
           " fruit per frame (kMaxFruitPerFrame in scene/spec/scene_spec.h; placing fruit without overlap costs the count squared); lower fruit[].count, or raise the limit there and rebuild";
}

// Reads one spec file, turning yaml-cpp's nodes into typed values with locations.
class Reader {
public:
    explicit Reader(std::filesystem::path file) : file_(std::move(file)) {}

    FileLoc Loc(const YAML::Node& node) const {
        for (const auto& [tree, loc] : overridden_) {
            if (Within(node, tree)) return loc;
        }
        const YAML::Mark m = node.Mark();
        return {file_.string(), m.line + 1, m.column + 1};
    }

    // Nodes an override put into this file's tree report the override's location.
    void Overridden(const YAML::Node& tree, const FileLoc& loc) { overridden_.emplace_back(tree, loc); }

    [[noreturn]] void Fail(const YAML::Node& node, const std::string& message) const {
        ThrowAt(Loc(node), message);
    }

    // Checks that `node` is a map whose keys are all in `allowed`.
    void ExpectMap(const YAML::Node& node, const std::string& what,
                   const std::vector<std::string>& allowed) const {
        if (!node.IsMap()) Fail(node, what + " must be a map with keys: " + JoinKeys(allowed));
        std::set<std::string> seen;
        for (const auto& entry : node) {
            if (!entry.first.IsScalar()) Fail(entry.first, what + " keys must be plain names, one of: " + JoinKeys(allowed));
            const std::string key = entry.first.as<std::string>();
            if (!seen.insert(key).second) Fail(entry.first, "key '" + key + "' appears twice in " + what + "; keep one");
            if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
            const std::string hint = Closest(key, allowed);
            Fail(entry.first, "unknown key '" + key + "' in " + what +
                                  (hint.empty() ? " (valid keys: " + JoinKeys(allowed) + ")"
                                                : " (did you mean '" + hint + "'?)"));
        }
    }

    double Number(const YAML::Node& node, const std::string& what) const {
        if (!node.IsScalar()) Fail(node, what + " must be a number");
        double value;
        try {
            value = node.as<double>();
        } catch (const YAML::Exception&) {
            Fail(node, what + " must be a number, not '" + node.Scalar() + "'");
        }
        if (!std::isfinite(value)) Fail(node, what + " must be a finite number, not " + node.Scalar());
        return value;
    }

    double Number(const YAML::Node& node, const std::string& what, double lo, double hi) const {
        const double value = Number(node, what);
        if (value < lo || value > hi) {
            Fail(node, what + " must lie in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "], not " +
                           node.Scalar());
        }
        return value;
    }

    int64_t Integer(const YAML::Node& node, const std::string& what, int64_t lo, int64_t hi) const {
        const double value = Number(node, what);
        if (value != std::floor(value)) Fail(node, what + " must be a whole number, not " + node.Scalar());
        if (value < lo || value > hi) {
            Fail(node, what + " must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                           "], not " + node.Scalar());
        }
        return static_cast<int64_t>(value);
    }

    std::string String(const YAML::Node& node, const std::string& what) const {
        if (!node.IsScalar()) Fail(node, what + " must be a string");
        return node.Scalar();
    }

    bool Bool(const YAML::Node& node, const std::string& what) const {
        const std::string v = String(node, what);
        if (v != "true" && v != "false") Fail(node, what + " must be true or false");
        return v == "true";
    }

    Eigen::Vector3d Vector3(const YAML::Node& node, const std::string& what) const {
        if (!node.IsSequence() || node.size() != 3) Fail(node, what + " must be a list of 3 numbers");
        return {Number(node[0], what), Number(node[1], what), Number(node[2], what)};
    }

    // sRGB colour in [0, 1] as the user writes it, returned in linear RGB for the renderer.
    Eigen::Vector3f Color(const YAML::Node& node, const std::string& what) const {
        if (!node.IsSequence() || node.size() != 3) {
            Fail(node, what + " must be a list of 3 sRGB values in [0, 1]");
        }
        Eigen::Vector3f srgb;
        for (int i = 0; i < 3; ++i) srgb[i] = static_cast<float>(Number(node[i], what, 0, 1));
        return SrgbToLinear(srgb);
    }

    // A constant or one of the distributions of docs/scene-spec.md, within [lo, hi].
    Scalar Distribution(const YAML::Node& node, const std::string& what, double lo = -1e300,
                        double hi = 1e300) const {
        Scalar s;
        s.loc = Loc(node);
        if (node.IsScalar()) {
            s.a = Number(node, what, lo, hi);
            return s;
        }
        ExpectMap(node, what, {"uniform", "normal", "log_uniform", "choice", "weights"});
        if (node.size() == 0) Fail(node, what + " needs one of uniform, normal, log_uniform, choice");
        if (node["uniform"] || node["log_uniform"]) {
            const bool log = static_cast<bool>(node["log_uniform"]);
            const YAML::Node range = log ? node["log_uniform"] : node["uniform"];
            const std::string name = log ? "log_uniform" : "uniform";
            if (!range.IsSequence() || range.size() != 2) Fail(range, what + ": " + name + " must be [low, high]");
            s.kind = log ? Scalar::Kind::kLogUniform : Scalar::Kind::kUniform;
            s.a = Number(range[0], what, lo, hi);
            s.b = Number(range[1], what, lo, hi);
            if (s.a > s.b) Fail(range, what + ": " + name + " low " + range[0].Scalar() + " is above high " + range[1].Scalar() + "; swap them");
            if (log && s.a <= 0) Fail(range, what + ": log_uniform bounds must be positive; use a low bound above 0");
        } else if (node["normal"]) {
            const YAML::Node n = node["normal"];
            ExpectMap(n, what + ".normal", {"mean", "std", "min", "max"});
            if (!n["mean"] || !n["std"]) Fail(n, what + ": normal needs mean and std");
            s.kind = Scalar::Kind::kNormal;
            s.a = Number(n["mean"], what + ".normal.mean");
            s.b = Number(n["std"], what + ".normal.std", 0, 1e300);
            s.min = n["min"] ? Number(n["min"], what + ".normal.min", lo, hi) : std::max(lo, -1e300);
            s.max = n["max"] ? Number(n["max"], what + ".normal.max", lo, hi) : std::min(hi, 1e300);
            if (s.min > s.max) Fail(n, what + ": normal min is above max; swap them");
            if (lo > -1e300 && !n["min"] && s.a - 3 * s.b < lo) Fail(n, what + ": normal can fall below " + FormatNumber(lo) + "; add min: " + FormatNumber(lo));
            if (hi < 1e300 && !n["max"] && s.a + 3 * s.b > hi) Fail(n, what + ": normal can rise above " + FormatNumber(hi) + "; add max: " + FormatNumber(hi));
            if (s.a + 3 * s.b < s.min || s.a - 3 * s.b > s.max) Fail(n, what + ": normal mean lies more than 3 std outside [min, max]");
        } else if (node["choice"]) {
            const YAML::Node c = node["choice"];
            if (!c.IsSequence() || c.size() == 0) Fail(c, what + ": choice must be a non-empty list");
            s.kind = Scalar::Kind::kChoice;
            for (const auto& v : c) s.choices.push_back(Number(v, what, lo, hi));
            if (const YAML::Node w = node["weights"]) {
                if (!w.IsSequence() || w.size() != c.size()) Fail(w, what + ": weights must list one number per choice");
                for (const auto& v : w) s.weights.push_back(Number(v, what + " weight", 0, 1e300));
                if (std::all_of(s.weights.begin(), s.weights.end(), [](double x) { return x == 0; })) Fail(w, what + ": weights must not all be zero");
            }
        } else {
            Fail(node, what + ": weights belong to a choice");
        }
        return s;
    }

    Vec3Spec Vector3Distribution(const YAML::Node& node, const std::string& what) const {
        if (!node.IsSequence() || node.size() != 3) {
            Fail(node, what + " must be a list of 3 numbers or distributions");
        }
        return {Distribution(node[0], what), Distribution(node[1], what), Distribution(node[2], what)};
    }

    const std::filesystem::path& file() const { return file_; }

private:
    static bool Within(const YAML::Node& node, const YAML::Node& tree) {
        if (node.is(tree)) return true;
        if (tree.IsSequence()) {
            for (const auto& child : tree) {
                if (Within(node, child)) return true;
            }
        }
        if (tree.IsMap()) {
            for (const auto& entry : tree) {
                if (Within(node, entry.first) || Within(node, entry.second)) return true;
            }
        }
        return false;
    }

    std::filesystem::path file_;
    std::vector<std::pair<YAML::Node, FileLoc>> overridden_;
};

// A key that must be present.
YAML::Node Required(const Reader& r, const YAML::Node& map, const std::string& key,
                    const std::string& what) {
    const YAML::Node node = map[key];
    if (!node) r.Fail(map, what + " needs '" + key + "'");
    return node;
}

CameraIntrinsics ReadIntrinsics(const Reader& r, const YAML::Node& node) {
    r.ExpectMap(node, "camera.intrinsics",
                {"width", "height", "fx", "fy", "cx", "cy", "distortion_model", "distortion_coeffs"});
    CameraIntrinsics k;
    k.name = "custom";
    for (const char* side : {"width", "height"}) {
        const std::string what = std::string("camera.intrinsics.") + side;
        const YAML::Node n = Required(r, node, side, "camera.intrinsics");
        const double asked = r.Number(n, what);
        if (asked > kMaxImageSide) r.Fail(n, ImageSideLimitMessage(what, std::llround(std::min(asked, 1e18))));
        (side[0] == 'w' ? k.width : k.height) = static_cast<int>(r.Integer(n, what, 1, kMaxImageSide));
    }
    k.fx = r.Number(Required(r, node, "fx", "camera.intrinsics"), "camera.intrinsics.fx");
    k.fy = r.Number(Required(r, node, "fy", "camera.intrinsics"), "camera.intrinsics.fy");
    if (k.fx <= 0) r.Fail(node["fx"], "camera.intrinsics.fx must be a positive focal length in pixels");
    if (k.fy <= 0) r.Fail(node["fy"], "camera.intrinsics.fy must be a positive focal length in pixels");
    // Below 1 px the camera rays overflow float (Embree aborts near 1e-20); no lens is that wide.
    if (k.fx < 1) r.Fail(node["fx"], "camera.intrinsics.fx must be at least 1 pixel (fx = width / 2 / tan(horizontal fov / 2))");
    if (k.fy < 1) r.Fail(node["fy"], "camera.intrinsics.fy must be at least 1 pixel (fy = height / 2 / tan(vertical fov / 2))");
    k.cx = node["cx"] ? r.Number(node["cx"], "camera.intrinsics.cx") : (k.width - 1) / 2.0;
    k.cy = node["cy"] ? r.Number(node["cy"], "camera.intrinsics.cy") : (k.height - 1) / 2.0;
    if (k.cx < -0.5 || k.cx > k.width - 0.5) {
        r.Fail(node["cx"], "camera.intrinsics.cx lies outside the image [-0.5, " + std::to_string(k.width) + " - 0.5]; a centred principal point is (width - 1) / 2");
    }
    if (k.cy < -0.5 || k.cy > k.height - 0.5) {
        r.Fail(node["cy"], "camera.intrinsics.cy lies outside the image [-0.5, " + std::to_string(k.height) + " - 0.5]; a centred principal point is (height - 1) / 2");
    }
    if (const YAML::Node m = node["distortion_model"]) {
        const auto model = ParseDistortionModel(r.String(m, "camera.intrinsics.distortion_model"));
        if (!model) r.Fail(m, "unknown distortion_model '" + m.Scalar() + "' (valid: none, brown_conrady, inverse_brown_conrady)");
        k.distortion = *model;
    }
    if (const YAML::Node c = node["distortion_coeffs"]) {
        if (!c.IsSequence() || c.size() != 5) r.Fail(c, "camera.intrinsics.distortion_coeffs must be 5 numbers [k1, k2, p1, p2, k3]");
        for (int i = 0; i < 5; ++i) k.coeffs[i] = r.Number(c[i], "camera.intrinsics.distortion_coeffs");
    }
    return k;
}

CameraSpec ReadCamera(const Reader& r, const YAML::Node& node) {
    r.ExpectMap(node, "camera", {"intrinsics", "preset", "look_at", "orbit"});
    CameraSpec c;
    c.loc = r.Loc(node);
    if (node["intrinsics"] && node["preset"]) r.Fail(node["preset"], "camera has both intrinsics and preset; keep one");
    if (const YAML::Node preset = node["preset"]) {
        r.ExpectMap(preset, "camera.preset", {"camera", "width", "height"});
        const std::string name = r.String(Required(r, preset, "camera", "camera.preset"), "camera.preset.camera");
        const int width = static_cast<int>(r.Integer(Required(r, preset, "width", "camera.preset"), "camera.preset.width", 1, 16384));
        const int height = static_cast<int>(r.Integer(Required(r, preset, "height", "camera.preset"), "camera.preset.height", 1, 16384));
        const auto found = FindRealSensePreset(name, width, height);
        if (!found) {
            std::string sizes;
            for (const auto& [w, h] : RealSenseResolutions()) sizes += (sizes.empty() ? "" : ", ") + std::to_string(w) + "x" + std::to_string(h);
            r.Fail(preset, "unknown RealSense preset " + name + " " + std::to_string(width) + "x" + std::to_string(height) + " (cameras: " + JoinKeys(RealSenseCameraNames()) + "; sizes: " + sizes + ")");
        }
        c.intrinsics = found->color;
        c.realsense = *found;
    } else {
        c.intrinsics = ReadIntrinsics(r, Required(r, node, "intrinsics", "camera (or give 'preset')"));
        if (const auto problem = IntrinsicsProblem(c.intrinsics)) r.Fail(node["intrinsics"], *problem);
    }
    if (node["look_at"] && node["orbit"]) r.Fail(node["orbit"], "camera has both look_at and orbit; keep one");
    if (const YAML::Node look = node["look_at"]) {
        r.ExpectMap(look, "camera.look_at", {"eye", "target", "up"});
        LookAtSpec& l = c.look_at.emplace();
        l.loc = r.Loc(look);
        l.eye = r.Vector3Distribution(Required(r, look, "eye", "camera.look_at"), "camera.look_at.eye");
        l.target = r.Vector3Distribution(Required(r, look, "target", "camera.look_at"), "camera.look_at.target");
        const auto eye = ConstantVector(l.eye), target = ConstantVector(l.target);
        if (eye && target && (*eye - *target).norm() < 1e-6) {
            r.Fail(look, "camera.look_at: eye and target coincide; move the eye away from the target");
        }
        if (look["up"]) {
            l.up = r.Vector3(look["up"], "camera.look_at.up");
            if (l.up.norm() < 1e-9) r.Fail(look["up"], "camera.look_at.up must not be zero");
        }
    } else if (const YAML::Node orbit = node["orbit"]) {
        r.ExpectMap(orbit, "camera.orbit", {"target", "distance_m", "azimuth_deg", "elevation_deg", "roll_deg"});
        OrbitSpec& o = c.orbit.emplace();
        o.loc = r.Loc(orbit);
        o.target = r.Vector3Distribution(Required(r, orbit, "target", "camera.orbit"), "camera.orbit.target");
        o.distance_m = r.Distribution(Required(r, orbit, "distance_m", "camera.orbit"), "camera.orbit.distance_m", 1e-3, 1e3);
        o.azimuth_deg = r.Distribution(Required(r, orbit, "azimuth_deg", "camera.orbit"), "camera.orbit.azimuth_deg");
        o.elevation_deg = r.Distribution(Required(r, orbit, "elevation_deg", "camera.orbit"), "camera.orbit.elevation_deg", -89.9, 89.9);
        if (orbit["roll_deg"]) o.roll_deg = r.Distribution(orbit["roll_deg"], "camera.orbit.roll_deg");
    } else {
        r.Fail(node, "camera needs look_at (eye, target) or orbit (target, distance_m, azimuth_deg, elevation_deg)");
    }
    return c;
}

BackgroundSpec ReadBackground(const Reader& r, const YAML::Node& node) {
    r.ExpectMap(node, "background", {"color", "images", "ground"});
    BackgroundSpec b;
    b.loc = r.Loc(node);
    if (node["color"]) b.color = r.Color(node["color"], "background.color");
    if (const YAML::Node images = node["images"]) {
        const std::string as_written = r.String(images, "background.images");
        const std::filesystem::path dir = r.file().parent_path() / as_written;
        b.images_loc = r.Loc(images);
        std::error_code ec;
        if (!std::filesystem::is_directory(dir, ec)) {
            r.Fail(images, "background.images: '" + as_written + "' is not a folder (looked for " + dir.string() + "; paths are relative to the spec's folder)");
        }
        for (std::filesystem::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
            std::string ext = it->path().extension().string();
            std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
            if (it->is_regular_file(ec) && (ext == ".png" || ext == ".jpg" || ext == ".jpeg")) b.images.push_back(it->path());
        }
        if (ec) r.Fail(images, "background.images: cannot list '" + dir.string() + "': " + ec.message());
        if (b.images.empty()) r.Fail(images, "background.images: '" + as_written + "' holds no .png, .jpg or .jpeg files; add some or remove the key");
        // Sorted, so that a frame picks the same file on every file system.
        std::sort(b.images.begin(), b.images.end());
    }
    if (const YAML::Node g = node["ground"]) {
        r.ExpectMap(g, "background.ground", {"material", "color", "texture", "height_m", "size_m"});
        // Presets: linear colour, roughness, reflectance at normal incidence.
        struct GroundPreset {
            const char* name;
            GroundKind kind;
            Eigen::Vector3f linear;
            Material material;
        };
        static const GroundPreset kGrounds[] = {
            {"soil", GroundKind::kSoil, {0.12f, 0.08f, 0.05f}, {0.9f, 0.04f}},
            {"plastic_mulch", GroundKind::kPlasticMulch, {0.005f, 0.005f, 0.0055f}, {0.3f, 0.05f}},  // black polyethylene film
            {"table", GroundKind::kTable, {0.34f, 0.32f, 0.27f}, {0.55f, 0.04f}},                    // a laminate bench top
        };
        const GroundPreset* preset = &kGrounds[0];
        if (const YAML::Node m = g["material"]) {
            const std::string name = r.String(m, "background.ground.material");
            preset = nullptr;
            for (const GroundPreset& p : kGrounds) {
                if (name == p.name) preset = &p;
            }
            if (!preset) r.Fail(m, "unknown background.ground.material '" + name + "' (valid: soil, plastic_mulch, table)");
        }
        b.ground_material = preset->material;
        b.ground_kind = preset->kind;
        if (const YAML::Node t = g["texture"]) {
            const std::string texture = r.String(t, "background.ground.texture");
            if (texture != "procedural" && texture != "none") r.Fail(t, "background.ground.texture must be procedural or none, not '" + texture + "'");
            b.ground_texture = texture == "procedural";
        }
        b.ground_color = g["color"] ? r.Color(g["color"], "background.ground.color") : preset->linear;
        if (g["height_m"]) b.ground_height_m = r.Number(g["height_m"], "background.ground.height_m");
        if (g["size_m"]) b.ground_size_m = r.Number(g["size_m"], "background.ground.size_m", 1e-3, 1e4);
    }
    return b;
}

AmbientSpec ReadAmbient(const Reader& r, const YAML::Node& node) {
    r.ExpectMap(node, "ambient", {"sky", "ground", "intensity"});
    AmbientSpec a;
    if (node["sky"]) a.sky = r.Color(node["sky"], "ambient.sky");
    if (node["ground"]) a.ground = r.Color(node["ground"], "ambient.ground");
    if (node["intensity"]) a.intensity = r.Distribution(node["intensity"], "ambient.intensity", 0, 1e3);
    return a;
}

LightSpec ReadLight(const Reader& r, const YAML::Node& node) {
    r.ExpectMap(node, "lights[]", {"type", "direction", "position", "color", "temperature_k", "intensity", "shadows"});
    LightSpec l;
    l.loc = r.Loc(node);
    const std::string type = r.String(Required(r, node, "type", "a light"), "lights[].type");
    if (type == "directional") {
        l.type = LightSpec::Type::kDirectional;
        l.direction = r.Vector3Distribution(Required(r, node, "direction", "a directional light"), "lights[].direction");
        if (IsConstantZero(l.direction)) r.Fail(node["direction"], "a light's direction must not be zero");
        if (node["position"]) r.Fail(node["position"], "a directional light has a direction, not a position; remove 'position' or use type: point");
    } else if (type == "point") {
        l.type = LightSpec::Type::kPoint;
        l.position = r.Vector3Distribution(Required(r, node, "position", "a point light"), "lights[].position");
        if (node["direction"]) r.Fail(node["direction"], "a point light has a position, not a direction; remove 'direction' or use type: directional");
    } else {
        r.Fail(node["type"], "unknown light type '" + type + "' (valid: directional, point)");
    }
    if (node["color"]) l.color = r.Color(node["color"], "lights[].color");
    if (node["temperature_k"]) l.temperature_k = r.Distribution(node["temperature_k"], "lights[].temperature_k", kMinTemperatureK, kMaxTemperatureK);
    if (node["shadows"]) l.shadows = r.Bool(node["shadows"], "lights[].shadows");
    l.intensity = node["intensity"] ? r.Distribution(node["intensity"], "lights[].intensity", 0, 1e6)
                                    : Scalar::Constant(1.0, l.loc);
    return l;
}

ColorSensorSpec ReadColorSensor(const Reader& r, const YAML::Node& node) {
    r.ExpectMap(node, "sensor.color", {"exposure_ev", "white_balance_k", "vignetting", "full_well_e", "read_noise_e"});
    ColorSensorSpec c;
    c.loc = r.Loc(node);
    if (node["exposure_ev"]) c.exposure_ev = r.Distribution(node["exposure_ev"], "sensor.color.exposure_ev", -10, 10);
    if (node["white_balance_k"]) c.white_balance_k = r.Distribution(node["white_balance_k"], "sensor.color.white_balance_k", kMinTemperatureK, kMaxTemperatureK);
    if (node["vignetting"]) c.vignetting = r.Distribution(node["vignetting"], "sensor.color.vignetting", 0, 1);
    if (node["full_well_e"]) c.full_well_e = r.Distribution(node["full_well_e"], "sensor.color.full_well_e", 0, 1e7);
    if (node["read_noise_e"]) c.read_noise_e = r.Distribution(node["read_noise_e"], "sensor.color.read_noise_e", 0, 1e4);
    if (c.read_noise_e.Highest() > 0 && c.full_well_e.Lowest() <= 0) {
        r.Fail(node["read_noise_e"], "sensor.color.read_noise_e needs full_well_e above 0 in every frame (the noise is counted in electrons of a full well); set full_well_e, e.g. 6000");
    }
    return c;
}

const std::vector<std::string> kShapeNames = {"conical", "long_conical", "globose", "cordate",
                                              "biconical", "wedged", "ovoid", "oblate"};

ProceduralBerrySpec ReadProcedural(const Reader& r, const YAML::Node& node) {
    r.ExpectMap(node, "fruit[].procedural", {"shape", "shape_weights", "width_m", "length_to_width", "ripeness", "bend", "achene_count", "lod", "peduncle", "variants"});
    ProceduralBerrySpec p;
    p.loc = r.Loc(node);
    const YAML::Node shape = node["shape"];
    if (!shape) {
        p.shapes = {"conical"};
    } else if (shape.IsScalar()) {
        p.shapes = {shape.Scalar()};
    } else if (shape.IsMap() && shape["choice"]) {
        r.ExpectMap(shape, "fruit[].procedural.shape", {"choice", "weights"});
        if (!shape["choice"].IsSequence() || shape["choice"].size() == 0) r.Fail(shape, "fruit[].procedural.shape.choice must be a non-empty list of shapes");
        for (const auto& v : shape["choice"]) p.shapes.push_back(r.String(v, "fruit[].procedural.shape"));
    } else {
        r.Fail(shape, "fruit[].procedural.shape must be a shape name or {choice: [...], weights: [...]}");
    }
    for (size_t i = 0; i < p.shapes.size(); ++i) {
        if (std::find(kShapeNames.begin(), kShapeNames.end(), p.shapes[i]) == kShapeNames.end()) {
            const std::string hint = Closest(p.shapes[i], kShapeNames);
            r.Fail(shape, "unknown strawberry shape '" + p.shapes[i] + "'" + (hint.empty() ? " (valid: " + JoinKeys(kShapeNames) + ")" : " (did you mean '" + hint + "'?)"));
        }
    }
    p.shape_index.kind = Scalar::Kind::kChoice;
    p.shape_index.loc = p.loc;
    for (size_t i = 0; i < p.shapes.size(); ++i) p.shape_index.choices.push_back(static_cast<double>(i));
    if (shape && shape.IsMap() && shape["weights"]) {
        const YAML::Node w = shape["weights"];
        if (!w.IsSequence() || w.size() != p.shapes.size()) r.Fail(w, "fruit[].procedural.shape.weights must list one number per shape");
        for (const auto& v : w) p.shape_index.weights.push_back(r.Number(v, "fruit[].procedural.shape.weights", 0, 1e300));
        if (std::all_of(p.shape_index.weights.begin(), p.shape_index.weights.end(), [](double x) { return x == 0; })) r.Fail(w, "fruit[].procedural.shape.weights must not all be zero");
    }
    p.width_m = node["width_m"] ? r.Distribution(node["width_m"], "fruit[].procedural.width_m", 0.005, 0.1) : Scalar::Constant(0.03);
    if (node["length_to_width"]) p.length_to_width = r.Distribution(node["length_to_width"], "fruit[].procedural.length_to_width", 0.3, 4);
    p.ripeness = node["ripeness"] ? r.Distribution(node["ripeness"], "fruit[].procedural.ripeness", 0, 1) : Scalar::Constant(0.85);
    if (node["bend"]) p.bend = r.Distribution(node["bend"], "fruit[].procedural.bend", -0.3, 0.3);
    if (node["achene_count"]) p.achene_count = r.Distribution(node["achene_count"], "fruit[].procedural.achene_count", 0, 1000);
    p.lod = node["lod"] ? r.Distribution(node["lod"], "fruit[].procedural.lod", 0, 1) : Scalar::Constant(0.3);
    if (node["peduncle"]) p.peduncle = r.Bool(node["peduncle"], "fruit[].procedural.peduncle");
    if (node["variants"]) p.variants = static_cast<int>(r.Integer(node["variants"], "fruit[].procedural.variants", 0, kMaxVariants));
    return p;
}

FoliageSpec ReadFoliage(const Reader& r, const YAML::Node& node) {
    r.ExpectMap(node, "foliage[]", {"count", "position", "yaw_deg", "leaf_count", "leaflet_length_m", "lod", "variants", "leaves"});
    FoliageSpec f;
    f.loc = r.Loc(node);
    if (node["count"]) f.count = r.Distribution(node["count"], "foliage[].count", 0, kMaxPlantsPerFrame);
    f.position = r.Vector3Distribution(Required(r, node, "position", "a foliage group"), "foliage[].position");
    f.yaw_deg = node["yaw_deg"] ? r.Distribution(node["yaw_deg"], "foliage[].yaw_deg") : Scalar{Scalar::Kind::kUniform, 0, 360};
    if (node["leaf_count"]) f.leaf_count = r.Distribution(node["leaf_count"], "foliage[].leaf_count", 1, 64);
    if (node["leaflet_length_m"]) f.leaflet_length_m = r.Distribution(node["leaflet_length_m"], "foliage[].leaflet_length_m", 0.04, 0.09);
    if (node["lod"]) f.lod = r.Distribution(node["lod"], "foliage[].lod", 0, 1);
    if (node["variants"]) f.variants = static_cast<int>(r.Integer(node["variants"], "foliage[].variants", 0, kMaxVariants));
    if (const YAML::Node leaves = node["leaves"]) {
        const std::string v = r.String(leaves, "foliage[].leaves");
        if (v != "geometry" && v != "cards") r.Fail(leaves, "foliage[].leaves must be geometry or cards");
        f.leaf_cards = v == "cards";
    }
    return f;
}

OrientationSpec ReadOrientation(const Reader& r, const YAML::Node& fruit) {
    OrientationSpec o;
    o.loc = r.Loc(fruit);
    if (fruit["direction"] && fruit["orientation"]) r.Fail(fruit["orientation"], "a fruit has both direction and orientation; keep one");
    if (fruit["direction"]) {
        o.direction = r.Vector3Distribution(fruit["direction"], "fruit[].direction");
        if (IsConstantZero(o.direction)) r.Fail(fruit["direction"], "fruit[].direction must not be zero");
    }
    if (const YAML::Node node = fruit["orientation"]) {
        o.loc = r.Loc(node);
        if (node.IsScalar()) {
            if (node.Scalar() != "uniform") r.Fail(node, "fruit[].orientation must be uniform, {hanging: {spread_deg}} or {uniform: {exclude: [...]}}");
            o.mode = OrientationSpec::Mode::kUniform;
        } else {
            r.ExpectMap(node, "fruit[].orientation", {"uniform", "hanging", "fixed"});
            if (node.size() != 1) r.Fail(node, "fruit[].orientation takes exactly one of uniform, hanging, fixed");
            const auto entry = *node.begin();
            const std::string mode = entry.first.as<std::string>();
            const YAML::Node body = entry.second;
            if (mode == "fixed") {
                o.direction = r.Vector3Distribution(body, "fruit[].orientation.fixed");
            } else {
                o.mode = mode == "uniform" ? OrientationSpec::Mode::kUniform : OrientationSpec::Mode::kHanging;
                if (!body.IsNull()) {
                    r.ExpectMap(body, "fruit[].orientation." + mode, mode == "hanging" ? std::vector<std::string>{"spread_deg", "exclude"} : std::vector<std::string>{"exclude"});
                    if (body["spread_deg"]) o.spread_deg = r.Distribution(body["spread_deg"], "fruit[].orientation.hanging.spread_deg", 0, 180);
                    if (const YAML::Node ex = body["exclude"]) {
                        if (!ex.IsSequence()) r.Fail(ex, "exclude must be a list of {azimuth_deg: [min, max], elevation_deg: [min, max]}");
                        for (const auto& region : ex) {
                            r.ExpectMap(region, "exclude[]", {"azimuth_deg", "elevation_deg"});
                            OrientationRegion g{-180, 180, -90, 90, r.Loc(region)};
                            for (const char* key : {"azimuth_deg", "elevation_deg"}) {
                                if (!region[key]) continue;
                                const YAML::Node range = region[key];
                                if (!range.IsSequence() || range.size() != 2) r.Fail(range, std::string("exclude[].") + key + " must be [min, max]");
                                const bool az = std::string(key) == "azimuth_deg";
                                const double lo = r.Number(range[0], std::string("exclude[].") + key, az ? -180 : -90, az ? 180 : 90);
                                const double hi = r.Number(range[1], std::string("exclude[].") + key, az ? -180 : -90, az ? 180 : 90);
                                if (lo >= hi) r.Fail(range, std::string("exclude[].") + key + " min must be below max; swap them or widen the range");
                                (az ? g.azimuth_min_deg : g.elevation_min_deg) = lo;
                                (az ? g.azimuth_max_deg : g.elevation_max_deg) = hi;
                            }
                            o.exclude.push_back(g);
                        }
                    }
                }
            }
        }
    }
    return o;
}

FruitSpec ReadFruit(const Reader& r, const YAML::Node& node) {
    r.ExpectMap(node, "fruit[]", {"count", "mesh", "stem", "tip", "scale", "procedural", "position", "direction", "orientation", "spin_deg", "occlusion"});
    FruitSpec f;
    f.loc = r.Loc(node);
    if (node["count"]) {
        f.count = r.Distribution(node["count"], "fruit[].count", 0);
        if (f.count.Highest() > kMaxFruitPerFrame) r.Fail(node["count"], FruitLimit("fruit[].count can reach " + std::to_string(std::llround(std::min(f.count.Highest(), 1e18))) + ", above"));
    }
    if (node["mesh"] && node["procedural"]) r.Fail(node["procedural"], "a fruit has both mesh and procedural; keep one");
    if (const YAML::Node p = node["procedural"]) {
        f.procedural = ReadProcedural(r, p);
        for (const char* key : {"stem", "tip", "scale"}) {
            if (node[key]) r.Fail(node[key], std::string("'") + key + "' belongs to a mesh fruit; a procedural berry knows its own stem and tip");
        }
    } else {
        const YAML::Node mesh = Required(r, node, "mesh", "a fruit (or give 'procedural')");
        f.mesh_as_written = r.String(mesh, "fruit[].mesh");
        f.mesh = r.file().parent_path() / f.mesh_as_written;
        f.mesh_loc = r.Loc(mesh);
        if (!std::filesystem::is_regular_file(f.mesh)) {
            r.Fail(mesh, "mesh file '" + f.mesh_as_written + "' not found (looked for " + f.mesh.string() + "; paths are relative to the spec's folder)");
        }
        // Without both, the mesh file's stem and tip nodes give the axis (checked when it loads).
        if (node["stem"] || node["tip"]) {
            const char* given = node["stem"] ? "stem" : "tip";
            const char* missing = node["stem"] ? "tip" : "stem";
            if (!node[missing]) r.Fail(node[given], std::string("fruit[].") + given + " needs fruit[]." + missing + " too (or neither: then the mesh file's empty 'stem' and 'tip' nodes give the axis)");
            f.axis = FruitSpec::StemTip{r.Vector3(node["stem"], "fruit[].stem"), r.Vector3(node["tip"], "fruit[].tip")};
            if ((f.axis->tip - f.axis->stem).norm() < 1e-9) r.Fail(node["tip"], "fruit[].tip must differ from fruit[].stem: they define the fruit's axis");
        }
        if (node["scale"]) f.scale = r.Number(node["scale"], "fruit[].scale", 1e-6, 1e6);
    }
    const YAML::Node position = Required(r, node, "position", "a fruit");
    if (position.IsScalar() && position.Scalar() == "on_plants") {
        f.on_plants = true;
    } else {
        if (!position.IsSequence()) r.Fail(position, "fruit[].position must be [x, y, z] (numbers or distributions) or on_plants");
        f.position = r.Vector3Distribution(position, "fruit[].position");
    }
    f.orientation = ReadOrientation(r, node);
    if (node["spin_deg"]) f.spin_deg = r.Distribution(node["spin_deg"], "fruit[].spin_deg");
    if (const YAML::Node range = node["occlusion"]) {
        if (!range.IsSequence() || range.size() != 2) r.Fail(range, "fruit[].occlusion must be [min, max], fractions of the fruit hidden (0 to 1)");
        f.occlusion = OcclusionRange{r.Number(range[0], "fruit[].occlusion", 0, 1), r.Number(range[1], "fruit[].occlusion", 0, 1), r.Loc(range)};
        if (f.occlusion->min > f.occlusion->max) r.Fail(range, "fruit[].occlusion min is above max; swap them");
    }
    return f;
}

}  // namespace

namespace {

std::string ReadSpecText(const std::filesystem::path& path, const std::string& missing_hint) {
    std::ifstream in(path, std::ios::binary);
    if (!in) ThrowBadInput(missing_hint);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

// Puts one override into this file's tree: follows the keys and list indices of its path that
// exist, adds the rest as maps, and replaces or adds the value at the end. What the override
// adds is checked by the reading that follows, like anything written in the spec.
void ApplyOverride(Reader& r, const YAML::Node& root, const SpecOverride& o) {
    std::vector<std::string> keys;
    std::stringstream path(o.path);
    for (std::string key; std::getline(path, key, '.');) {
        if (key.empty()) ThrowAt(o.loc, "override '" + o.path + "': empty key in the path; write keys joined by single dots, like lights.0.intensity");
        keys.push_back(key);
    }
    if (keys.empty()) ThrowAt(o.loc, "override '': empty key path; write keys joined by single dots, like lights.0.intensity");
    YAML::Node value = YAML::Load(o.value_yaml);
    YAML::Node node;  // moved along with reset(): assigning a Node would overwrite what it refers to
    node.reset(root);
    std::string walked;
    for (size_t i = 0; i < keys.size(); ++i) {
        const std::string& key = keys[i];
        const std::string where = walked.empty() ? "the spec" : walked;
        const YAML::Node& here = node;  // const lookups never insert
        if (here.IsSequence()) {
            const bool index = std::all_of(key.begin(), key.end(), [](char c) { return c >= '0' && c <= '9'; });
            if (!index || key.size() > 9 || std::stoul(key) >= here.size()) {
                ThrowAt(o.loc, "override '" + o.path + "': " + where + " is a list of " + std::to_string(here.size()) +
                                   "; '" + key + "' is not one of its indices (0 to " + std::to_string(static_cast<int64_t>(here.size()) - 1) + ")");
            }
            node.reset(here[std::stoul(key)]);
        } else if (here.IsMap() && here[key]) {
            node.reset(here[key]);
        } else if (here.IsMap() || here.IsNull()) {
            YAML::Node added = value;
            for (size_t j = keys.size() - 1; j > i; --j) {
                YAML::Node map(YAML::NodeType::Map);
                map[keys[j]] = added;
                added.reset(map);
            }
            node[key] = added;
            for (const auto& entry : node) {
                if (entry.first.Scalar() == key) r.Overridden(entry.first, o.loc);
            }
            r.Overridden(added, o.loc);
            return;
        } else {
            ThrowAt(o.loc, "override '" + o.path + "': " + where + " is a single value, so '" + key + "' cannot be under it");
        }
        walked += (walked.empty() ? "" : ".") + key;
    }
    node = value;
    r.Overridden(value, o.loc);
}

// `include: base.yaml` loads a complete base spec; each top-level section this file gives
// replaces the base's section whole, the others are inherited (docs/scene-spec.md).
SceneSpec Parse(const std::string& yaml_text, const std::filesystem::path& name,
                std::vector<std::filesystem::path>& include_stack, const std::vector<SpecOverride>& overrides) {
    Reader r(name);
    YAML::Node root;
    try {
        root = YAML::Load(yaml_text);
    } catch (const YAML::ParserException& e) {
        ThrowAt({name.string(), e.mark.line + 1, e.mark.column + 1}, "YAML syntax error: " + e.msg);
    }
    if (!root || root.IsNull()) ThrowAt({name.string(), 1, 1}, "the spec is empty; see docs/scene-spec.md");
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
    r.ExpectMap(root, "the spec", {"include", "seed", "frames", "camera", "background", "ambient", "lights", "fruit", "foliage", "sensor", "output"});

    SceneSpec spec;
    YAML::Emitter resolved;  // this file's YAML, or the base's with this file's sections put in
    if (const YAML::Node inc = root["include"]) {
        const std::filesystem::path path = name.parent_path() / r.String(inc, "include");
        const std::filesystem::path canonical = std::filesystem::weakly_canonical(path);
        std::string chain;
        for (const auto& p : include_stack) chain += p.filename().string() + " -> ";
        if (std::find(include_stack.begin(), include_stack.end(), canonical) != include_stack.end()) {
            r.Fail(inc, "include cycle: " + chain + canonical.filename().string() + "; remove one of the includes");
        }
        if (!std::filesystem::is_regular_file(path)) r.Fail(inc, "included spec '" + inc.Scalar() + "' not found (looked for " + path.string() + ")");
        include_stack.push_back(canonical);
        spec = Parse(ReadSpecText(path, path.string() + ": cannot read the included spec"), path, include_stack, inherited);
        include_stack.pop_back();
        // A fresh node, never assigned from `root`: yaml-cpp's Node assignment aliases.
        YAML::Node merged = YAML::Load(spec.source_yaml);
        for (const auto& entry : root) {
            if (entry.first.as<std::string>() != "include") merged[entry.first.as<std::string>()] = entry.second;
        }
        resolved << merged;
    } else {
        resolved << root;
    }
    spec.file = name;
    if (root["seed"]) spec.seed = static_cast<uint64_t>(r.Integer(root["seed"], "seed", 0, (int64_t{1} << 53)));
    if (root["frames"]) {
        if (r.Number(root["frames"], "frames") > kMaxFrames) {
            r.Fail(root["frames"], "frames " + root["frames"].Scalar() + " is above the limit of " + std::to_string(kMaxFrames) +
                                       " frames per dataset, which cannot be raised: annotations.json holds every frame and is built in memory; render several datasets with different seeds");
        }
        spec.frames = r.Integer(root["frames"], "frames", 1, kMaxFrames);
    }
    const bool base = static_cast<bool>(root["include"]);
    if (root["camera"] || !base) spec.camera = ReadCamera(r, Required(r, root, "camera", "the spec"));
    if (root["background"]) spec.background = ReadBackground(r, root["background"]);
    if (root["ambient"]) spec.ambient = ReadAmbient(r, root["ambient"]);
    if (const YAML::Node lights = root["lights"]) {
        if (!lights.IsSequence()) r.Fail(lights, "lights must be a list of lights, each starting with '- '");
        if (lights.size() > kMaxLights) {
            r.Fail(lights, std::to_string(lights.size()) + " lights: the renderer shades at most " + std::to_string(kMaxLights) + "; keep the brightest");
        }
        spec.lights.clear();
        for (const auto& l : lights) spec.lights.push_back(ReadLight(r, l));
    }
    if (root["fruit"] || !base) {
        const YAML::Node fruit = Required(r, root, "fruit", "the spec");
        if (!fruit.IsSequence()) r.Fail(fruit, "fruit must be a list of fruit groups");
        if (fruit.size() == 0) r.Fail(fruit, "fruit is empty: a dataset needs at least one fruit to annotate");
        spec.fruit.clear();
        double most = 0;
        for (const auto& f : fruit) {
            spec.fruit.push_back(ReadFruit(r, f));
            most += spec.fruit.back().count.Highest();
        }
        if (most > kMaxFruitPerFrame) {
            r.Fail(fruit, FruitLimit("up to " + std::to_string(static_cast<int64_t>(most)) + " fruit per frame exceed"));
        }
        if (most < 1) r.Fail(fruit, "every fruit count is 0: a dataset needs at least one fruit to annotate; raise a fruit[].count above 0");
    }
    if (const YAML::Node foliage = root["foliage"]) {
        if (!foliage.IsSequence()) r.Fail(foliage, "foliage must be a list of plant groups, each starting with '- '");
        spec.foliage.clear();
        double most = 0;
        for (const auto& f : foliage) {
            spec.foliage.push_back(ReadFoliage(r, f));
            most += spec.foliage.back().count.Highest();
        }
        if (most > kMaxPlantsPerFrame) {
            r.Fail(foliage, "up to " + std::to_string(static_cast<int64_t>(most)) + " plants per frame exceed the limit of " + std::to_string(kMaxPlantsPerFrame) + " (kMaxPlantsPerFrame in scene/spec/scene_spec.h; every plant costs ~15-60k triangles); lower foliage[].count, or raise the limit there and rebuild");
        }
    }
    if (const YAML::Node sensor = root["sensor"]) {
        r.ExpectMap(sensor, "sensor", {"depth_noise", "depth_alignment", "color"});
        if (sensor["color"]) spec.sensor.color = ReadColorSensor(r, sensor["color"]);
        spec.sensor.loc = r.Loc(sensor);
        if (const YAML::Node noise = sensor["depth_noise"]) {
            const std::string v = r.String(noise, "sensor.depth_noise");
            if (v != "none" && v != "realsense") r.Fail(noise, "sensor.depth_noise must be none or realsense");
            spec.sensor.realsense_depth = v == "realsense";
        }
        if (const YAML::Node align = sensor["depth_alignment"]) {
            const std::string v = r.String(align, "sensor.depth_alignment");
            if (v != "aligned_to_color" && v != "depth") r.Fail(align, "sensor.depth_alignment must be aligned_to_color or depth");
            spec.sensor.depth_alignment = v == "depth" ? DepthAlignment::kDepth : DepthAlignment::kAlignedToColor;
            spec.sensor.alignment_loc = r.Loc(align);
        }
    }
    double plants = 0;
    for (const FoliageSpec& g : spec.foliage) plants += g.count.Lowest();
    for (const FruitSpec& f : spec.fruit) {
        if (f.on_plants && plants < 1) ThrowAt(f.loc, "fruit[].position: on_plants needs at least one plant in every frame; add a foliage group with count >= 1");
    }
        if (spec.sensor.realsense_depth && !spec.camera.realsense) {
        ThrowAt(spec.sensor.loc, "sensor.depth_noise: realsense needs camera.preset (the stereo baseline comes from the camera model)");
    }
    if (spec.sensor.depth_alignment == DepthAlignment::kDepth && !spec.sensor.realsense_depth) {
        ThrowAt(spec.sensor.alignment_loc, "sensor.depth_alignment: depth needs sensor.depth_noise: realsense (ideal depth has no depth imager of its own: it is rendered on the colour grid)");
    }
    if (const YAML::Node out = root["output"]) {
        r.ExpectMap(out, "output", {"image_format", "jpeg_quality"});
        if (out["image_format"]) {
            spec.output.image_format = r.String(out["image_format"], "output.image_format");
            if (spec.output.image_format != "png" && spec.output.image_format != "jpg") {
                r.Fail(out["image_format"], "output.image_format must be png or jpg");
            }
        }
        if (out["jpeg_quality"]) spec.output.jpeg_quality = static_cast<int>(r.Integer(out["jpeg_quality"], "output.jpeg_quality", 1, 100));
    }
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
    return std::string("# Resolved by berrysynth from ") + spec.file.filename().string() + "\n" + out.c_str() + "\n";
}

SceneSpec LoadSceneSpec(const std::filesystem::path& path, const std::vector<SpecOverride>& overrides) {
    return ParseSceneSpec(ReadSpecText(path, path.string() + ": cannot read the spec file (does it exist?)"), path, overrides);
}

SweepSpec LoadSweepSpec(const std::filesystem::path& path) {
    const std::string text = ReadSpecText(path, path.string() + ": cannot read the sweep file (does it exist?)");
    Reader r(path);
    YAML::Node root;
    try {
        root = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
        ThrowAt({path.string(), e.mark.line + 1, e.mark.column + 1}, "YAML syntax error: " + e.msg);
    }
    if (!root || root.IsNull()) ThrowAt({path.string(), 1, 1}, "the sweep file is empty; see docs/scene-spec.md, Sweeps");
    r.ExpectMap(root, "the sweep", {"base", "grid", "points"});
    SweepSpec sweep;
    sweep.file = path;
    const YAML::Node base = Required(r, root, "base", "the sweep");
    sweep.base = path.parent_path() / r.String(base, "base");
    if (!std::filesystem::is_regular_file(sweep.base)) r.Fail(base, "base spec '" + base.Scalar() + "' not found (looked for " + sweep.base.string() + ")");
    const YAML::Node grid = root["grid"], points = root["points"];
    if (static_cast<bool>(grid) == static_cast<bool>(points)) {
        r.Fail(root, "the sweep needs one of grid (lists of values to combine) and points (a list of override sets)");
    }
    auto make_override = [&](const YAML::Node& key, const YAML::Node& value) {
        YAML::Emitter text;
        text << YAML::Flow << value;
        return SpecOverride{r.String(key, "an override path"), text.c_str(), r.Loc(key)};
    };
    std::vector<std::vector<SpecOverride>> sets;
    if (grid) {
        if (!grid.IsMap() || grid.size() == 0) r.Fail(grid, "grid must map override paths to lists of values, like lights.0.intensity: [1, 2]");
        sets.emplace_back();
        for (const auto& entry : grid) {
            const YAML::Node values = entry.second;
            if (!values.IsSequence() || values.size() == 0) r.Fail(values, "grid: " + r.String(entry.first, "an override path") + " needs a non-empty list of values, like [1, 2]");
            if (sets.size() * values.size() > kMaxSweepPoints) r.Fail(values, "the grid has more than " + std::to_string(kMaxSweepPoints) + " points; use fewer values");
            std::vector<std::vector<SpecOverride>> longer;
            for (const auto& set : sets) {
                for (const auto& v : values) {
                    longer.push_back(set);
                    longer.back().push_back(make_override(entry.first, v));
                }
            }
            sets = std::move(longer);
        }
    } else {
        if (!points.IsSequence() || points.size() == 0) r.Fail(points, "points must be a non-empty list of override sets, like - {lights.0.intensity: 2}");
        if (points.size() > kMaxSweepPoints) r.Fail(points, "more than " + std::to_string(kMaxSweepPoints) + " points; split the sweep");
        for (const auto& p : points) {
            if (!p.IsMap() || p.size() == 0) r.Fail(p, "a point must be a non-empty map of override paths to values, like {lights.0.intensity: 2}");
            sets.emplace_back();
            for (const auto& entry : p) sets.back().push_back(make_override(entry.first, entry.second));
        }
    }
    std::map<std::string, size_t> names;
    for (std::vector<SpecOverride>& set : sets) {
        std::set<std::string> paths;
        SweepPoint point;
        for (const SpecOverride& o : set) {
            if (!paths.insert(o.path).second) ThrowAt(o.loc, "override '" + o.path + "' appears twice in one point; keep one");
            point.name += (point.name.empty() ? "" : ",") + o.path + "=" + o.value_yaml;
        }
        for (char& c : point.name) {
            if (!std::isalnum(static_cast<unsigned char>(c)) && !std::strchr("._+-=,", c)) c = '_';
        }
        point.overrides = std::move(set);
        const auto [it, fresh] = names.emplace(point.name, sweep.points.size());
        if (!fresh) {
            ThrowAt(point.overrides.front().loc, "points " + std::to_string(it->second) + " and " + std::to_string(sweep.points.size()) +
                                                     " would both be written to '" + point.name + "'; make their values differ");
        }
        sweep.points.push_back(std::move(point));
    }
    return sweep;
}

}  // namespace berrysynth::scene
