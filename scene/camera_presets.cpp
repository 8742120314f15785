#include "scene/camera_presets.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "scene/error.h"
#include "scene/rng.h"
#include "scene/spec/scalar.h"

namespace berrysynth::scene {
namespace {

// All numbers below come from reference/camera_and_formats.md; [P]/[S]/[D] as tagged there.
//
// Depth (left IR, rectified): librealsense reads a K per resolution from the unit's calibration
// table [P d400-private.cpp]. The nominal values are derived [D §1.3] from the datasheet's
// vertical FOV at 1280x720 (f = (H/2) / tan(VFOV/2), square pixels) and then:
//   848x480 = 1280x720 scaled by 480/720 (the §2.1 table's f ≈ 433 for the D435),
//   640x480 = D415: the same 2/3 scale (its 1920x1080 imager scaled to 480 rows, then cropped);
//             D435/D455: 0.6 x the 1280x720 value (their 1280x800 imager scaled to 480 rows, then
//             cropped). §1.3 brackets this stream at 390-399 px; 399 is the datasheet's VGA VFOV
//             of 62°, 390 the imager geometry. We take 390 because it is the same rule as the
//             other resolutions (scale the imager, crop to the aspect ratio) and real units'
//             calibrations sit at or below 390.
// Colour: librealsense converts one normalised K per unit to every resolution, cropping
// whichever axis the requested aspect ratio cuts [P get_d400_color_stream_intrinsic], so a 4:3
// stream from a 16:9 calibration is a centre crop. The calibration is taken as
//   D415/D435: 1920x1080 (OV2740), VFOV 42.5° (the commonly quoted 69.4° x 42.5°),
//   D455: 1280x800 (OV9782, assumed [D]), HFOV 90° (the datasheet's 90° x 65° x 98° disagree
//         with each other for square pixels; the horizontal one is the sensor's full width).
// Projector (active stereo):
//   D435: "an AMS Princeton Optronics projector with a wider emission angle but fewer spots
//         (~5000)" [P Intel white paper "Projectors for D400 Series Depth Cameras",
//         dev.intelrealsense.com/docs/projectors]; field of projection 86°±3° x 57°±3°
//         (D 94°) [S FRAMOS D435e manual V1.0 §3.3, its "Wide" projector, 360 mW average].
//   D415: two AMS Heptagon projectors [P same white paper]; their field and dot count were not
//         found: UNVERIFIED, taken as one projector covering the D415 depth field (65° x 40°)
//         with 5000 dots.
//   D455: UNVERIFIED, taken as the D435's projector.
//   Position: between the two imagers on every model (the white paper's figure 1); the exact
//   offset was not found: UNVERIFIED, taken as the midpoint of the baseline.
struct CameraFacts {
    const char* name;
    double baseline_m;         // [P] realsense-ros urdf xacros *_depth_to_infra2_offset
    double color_x_m;          // [P] xacros *_depth_to_color_offset along ROS y, as optical x
    double max_range_m;        // [P]/[S] §1.1 / §1.3 "Max"
    double depth_vfov_hd_deg;  // [S] datasheet depth VFOV at 1280x720
    double depth_vga_scale;    // 640x480 focal length over the 1280x720 one (see above)
    int color_calib_width;
    int color_calib_height;
    double color_calib_f_px;
    double projector_hfov_deg, projector_vfov_deg;  // see "Projector" above
};

double FocalForFov(double pixels, double fov_deg) {
    return 0.5 * pixels / std::tan(0.5 * fov_deg * std::numbers::pi / 180);
}

const std::array<CameraFacts, 3>& Cameras() {
    static const std::array<CameraFacts, 3> cameras = {{
        {"d415", 0.055, -0.015, 10.0, 40.0, 2.0 / 3.0, 1920, 1080, FocalForFov(1080, 42.5), 65, 40},
        {"d435", 0.050, -0.015, 10.0, 58.0, 0.6, 1920, 1080, FocalForFov(1080, 42.5), 86, 57},
        // §1.3: "~6 m recommended" for the D455's depth.
        {"d455", 0.095, 0.059, 6.0, 58.0, 0.6, 1280, 800, FocalForFov(1280, 90.0), 86, 57},
    }};
    return cameras;
}

std::string Lower(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

const CameraFacts* FindFacts(std::string_view camera) {
    const std::string name = Lower(camera);
    for (const CameraFacts& c : Cameras()) {
        if (name == c.name) return &c;
    }
    return nullptr;
}

bool Offered(int width, int height) {
    for (const auto& [w, h] : RealSenseResolutions()) {
        if (w == width && h == height) return true;
    }
    return false;
}

CameraIntrinsics MakeIntrinsics(const CameraFacts& c, RealSenseStream stream, int width,
                                int height) {
    CameraIntrinsics k;
    k.name = std::string("realsense_") + c.name + "_" + RealSenseStreamName(stream);
    k.width = width;
    k.height = height;
    // A centred principal point in the pixel-centre convention (§1.2, same as OpenCV and BOP).
    k.cx = (width - 1) / 2.0;
    k.cy = (height - 1) / 2.0;
    k.coeffs = {0, 0, 0, 0, 0};
    double f = 0;
    if (stream == RealSenseStream::kDepth) {
        const double f_hd = FocalForFov(720, c.depth_vfov_hd_deg);
        if (height == 720) {
            f = f_hd;
        } else if (width == 848) {
            f = f_hd * 480.0 / 720.0;
        } else {
            f = f_hd * c.depth_vga_scale;
        }
        // "All coefficients are zeroed since rectified depth is defined as CS origin" [P].
        k.distortion = DistortionModel::kBrownConrady;
    } else {
        const double calib_aspect = static_cast<double>(c.color_calib_height) / c.color_calib_width;
        const double aspect = static_cast<double>(height) / width;
        // The axis that is not cropped keeps the calibration's scale.
        f = aspect > calib_aspect ? c.color_calib_f_px * height / c.color_calib_height
                                  : c.color_calib_f_px * width / c.color_calib_width;
        // Real units carry five calibrated coefficients; nominal ones are zero (§1.2 note).
        k.distortion = DistortionModel::kInverseBrownConrady;
    }
    k.fx = k.fy = f;
    return k;
}

RealSenseCamera MakeCamera(const CameraFacts& c) {
    RealSenseCamera cam;
    cam.name = c.name;
    cam.baseline_m = c.baseline_m;
    cam.color_in_depth_m = Eigen::Vector3d(c.color_x_m, 0, 0);
    cam.max_range_m = c.max_range_m;
    cam.projector_hfov_deg = c.projector_hfov_deg;
    cam.projector_vfov_deg = c.projector_vfov_deg;
    cam.projector_dots = 5000;
    cam.projector_in_depth_m = Eigen::Vector3d(c.baseline_m / 2, 0, 0);
    return cam;
}

// ---- fold check -------------------------------------------------------------------------------

Eigen::Matrix2d DistortJacobian(const CameraIntrinsics& k, const Eigen::Vector2d& p) {
    const double h = 1e-6;
    Eigen::Matrix2d j;
    j.col(0) =
        (Distort(k, p + Eigen::Vector2d(h, 0)) - Distort(k, p - Eigen::Vector2d(h, 0))) / (2 * h);
    j.col(1) =
        (Distort(k, p + Eigen::Vector2d(0, h)) - Distort(k, p - Eigen::Vector2d(0, h))) / (2 * h);
    return j;
}

// Walks rays outward from the optical axis in undistorted coordinates: the distortion is usable
// when each ray leaves the image before the map's Jacobian stops being positive (a fold) and
// before the ray is nearly parallel to the image plane.
std::optional<std::string> DistortionProblem(const CameraIntrinsics& k) {
    if (k.distortion == DistortionModel::kNone) return std::nullopt;
    if (std::all_of(k.coeffs.begin(), k.coeffs.end(), [](double c) { return c == 0; })) {
        return std::nullopt;
    }
    const double x0 = (-0.5 - k.cx) / k.fx, x1 = (k.width - 0.5 - k.cx) / k.fx;
    const double y0 = (-0.5 - k.cy) / k.fy, y1 = (k.height - 0.5 - k.cy) / k.fy;
    const auto inside = [&](const Eigen::Vector2d& q) {
        return q.x() >= x0 && q.x() <= x1 && q.y() >= y0 && q.y() <= y1;
    };
    constexpr int kDirections = 360;
    constexpr double kMaxRadius = 6.0;  // 80.5° off axis: beyond that no lens is Brown-Conrady
    // About two pixels near the centre: a stretch where the Jacobian turns negative and back
    // within two pixels would need coefficients far outside any real lens.
    const double step = 2.0 / std::max(k.fx, k.fy);
    for (int i = 0; i < kDirections; ++i) {
        const double a = 2 * std::numbers::pi * i / kDirections;
        const Eigen::Vector2d dir(std::cos(a), std::sin(a));
        double r = 0;
        for (;; r += step) {
            const Eigen::Vector2d p = r * dir;
            if (DistortJacobian(k, p).determinant() <= 0) {
                return "the distortion coefficients fold the image (the lens model turns back on "
                       "itself " +
                       std::to_string(
                           static_cast<int>(std::lround(std::atan(r) * 180 / std::numbers::pi))) +
                       "° off axis, inside the image); check their signs and order [k1, k2, p1, "
                       "p2, k3]";
            }
            if (!inside(Distort(k, p))) break;
            if (r > kMaxRadius) {
                return "the distortion coefficients compress the image so much that its edge "
                       "lies beyond 80° off axis; check their signs and order [k1, k2, p1, p2, "
                       "k3]";
            }
        }
    }
    return std::nullopt;
}

// ---- intrinsics files ---------------------------------------------------------------------------

class FileReader {
  public:
    explicit FileReader(std::filesystem::path file) : file_(std::move(file)) {}

    FileLoc Loc(const YAML::Node& node) const {
        const YAML::Mark m = node.Mark();
        if (m.line < 0) return {file_.string(), 0, 0};
        return {file_.string(), m.line + 1, m.column + 1};
    }
    [[noreturn]] void Fail(const YAML::Node& node, const std::string& message) const {
        ThrowAt(Loc(node), message);
    }

    // Looks a key up case-insensitively (rs-enumerate-devices prints "PPX", "Fx", ...).
    YAML::Node Find(const YAML::Node& map, const std::string& key) const {
        for (const auto& entry : map) {
            if (entry.first.IsScalar() && Lower(entry.first.Scalar()) == key) return entry.second;
        }
        return YAML::Node(YAML::NodeType::Undefined);
    }

    YAML::Node Required(const YAML::Node& map, const std::string& key,
                        const std::string& what) const {
        YAML::Node n = Find(map, key);
        if (!n.IsDefined()) Fail(map, what + " needs '" + key + "'");
        return n;
    }

    double Number(const YAML::Node& node, const std::string& what) const {
        if (!node.IsScalar()) Fail(node, what + " must be a number");
        double value = 0;
        try {
            value = node.as<double>();
        } catch (const YAML::Exception&) {
            Fail(node, what + " must be a number, not '" + node.Scalar() + "'");
        }
        if (!std::isfinite(value))
            Fail(node, what + " must be a finite number, not " + node.Scalar());
        return value;
    }

    int Integer(const YAML::Node& node, const std::string& what, int lo, int hi) const {
        const double value = Number(node, what);
        if (value != std::floor(value) || value < lo || value > hi) {
            Fail(node, what + " must be a whole number in [" + std::to_string(lo) + ", " +
                           std::to_string(hi) + "], not " + node.Scalar());
        }
        return static_cast<int>(value);
    }

  private:
    std::filesystem::path file_;
};

const std::vector<std::string>& IntrinsicsKeys() {
    static const std::vector<std::string> keys = {"width", "height", "ppx",    "ppy", "fx",
                                                  "fy",    "model",  "coeffs", "name"};
    return keys;
}

std::string Join(const std::vector<std::string>& items) {
    std::string out;
    for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
    return out;
}

std::optional<DistortionModel> ParseRealSenseModel(const std::string& text, bool* unsupported) {
    std::string s = Lower(text);
    std::replace(s.begin(), s.end(), ' ', '_');
    std::replace(s.begin(), s.end(), '-', '_');
    if (s.rfind("rs2_distortion_", 0) == 0) s = s.substr(15);
    *unsupported = s == "ftheta" || s == "kannala_brandt4";
    // librealsense projects MODIFIED and INVERSE Brown-Conrady with one formula (rs.cpp,
    // rs2_project_point_to_pixel), so a modified file reads as inverse without loss.
    if (s == "modified_brown_conrady") return DistortionModel::kInverseBrownConrady;
    return ParseDistortionModel(s);
}

CameraIntrinsics ReadStream(const FileReader& r, const YAML::Node& node, RealSenseStream stream,
                            const std::filesystem::path& file) {
    const std::string what = RealSenseStreamName(stream) + " intrinsics";
    std::vector<std::string> seen;
    for (const auto& entry : node) {
        const std::string key = entry.first.IsScalar() ? Lower(entry.first.Scalar()) : "";
        const auto& keys = IntrinsicsKeys();
        if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
            r.Fail(entry.first, "unknown key '" + entry.first.Scalar() + "' in " + what +
                                    " (valid keys: " + Join(keys) + ")");
        }
        // yaml-cpp keeps duplicates and Find() would silently take the first one.
        if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
            r.Fail(entry.first, "duplicate key '" + entry.first.Scalar() + "' in " + what);
        }
        seen.push_back(key);
    }
    CameraIntrinsics k;
    for (const char* side : {"width", "height"}) {
        const YAML::Node n = r.Required(node, side, what);
        const double asked = r.Number(n, what + ": " + side);
        if (asked > kMaxImageSide) r.Fail(n, ImageSideLimitMessage(what + ": " + side, std::llround(std::min(asked, 1e18))));
        (side[0] == 'w' ? k.width : k.height) = r.Integer(n, what + ": " + side, 1, kMaxImageSide);
    }
    const YAML::Node fx = r.Required(node, "fx", what), fy = r.Required(node, "fy", what);
    const YAML::Node ppx = r.Required(node, "ppx", what), ppy = r.Required(node, "ppy", what);
    k.fx = r.Number(fx, what + ": fx");
    k.fy = r.Number(fy, what + ": fy");
    if (k.fx <= 0) r.Fail(fx, what + ": fx must be a positive focal length in pixels");
    if (k.fy <= 0) r.Fail(fy, what + ": fy must be a positive focal length in pixels");
    // librealsense writes focal lengths in pixels; below 1 px the value is in another unit
    // (metres, or normalised by the image size), and the renderer's rays would overflow.
    if (k.fx < 1) r.Fail(fx, what + ": fx must be at least 1 pixel (librealsense gives focal lengths in pixels, not metres or normalised units)");
    if (k.fy < 1) r.Fail(fy, what + ": fy must be at least 1 pixel (librealsense gives focal lengths in pixels, not metres or normalised units)");
    k.cx = r.Number(ppx, what + ": ppx");
    k.cy = r.Number(ppy, what + ": ppy");
    if (k.cx < -0.5 || k.cx > k.width - 0.5) {
        r.Fail(ppx, what + ": ppx lies outside the image [-0.5, " + std::to_string(k.width) +
                        " - 0.5]; librealsense measures it in pixels from the left edge");
    }
    if (k.cy < -0.5 || k.cy > k.height - 0.5) {
        r.Fail(ppy, what + ": ppy lies outside the image [-0.5, " + std::to_string(k.height) +
                        " - 0.5]; librealsense measures it in pixels from the top edge");
    }
    k.distortion = stream == RealSenseStream::kColor ? DistortionModel::kInverseBrownConrady
                                                     : DistortionModel::kBrownConrady;
    if (const YAML::Node m = r.Find(node, "model"); m.IsDefined()) {
        if (!m.IsScalar()) r.Fail(m, what + ": model must be a distortion model name");
        bool unsupported = false;
        const auto model = ParseRealSenseModel(m.Scalar(), &unsupported);
        if (!model) {
            r.Fail(m, what + ": distortion model '" + m.Scalar() + "' is " +
                          (unsupported ? "not supported by berrysynth" : "unknown") +
                          " (valid: None, Brown Conrady, Inverse Brown Conrady, Modified Brown "
                          "Conrady)");
        }
        k.distortion = *model;
    }
    const YAML::Node coeffs = r.Find(node, "coeffs");
    if (coeffs.IsDefined()) {
        if (!coeffs.IsSequence() || coeffs.size() != 5) {
            r.Fail(coeffs, what + ": coeffs must be 5 numbers [k1, k2, p1, p2, k3]");
        }
        for (int i = 0; i < 5; ++i) k.coeffs[i] = r.Number(coeffs[i], what + ": coeffs");
    }
    if (const auto problem = DistortionProblem(k)) {
        r.Fail(coeffs.IsDefined() ? coeffs : node, what + ": " + *problem);
    }
    if (const YAML::Node n = r.Find(node, "name"); n.IsDefined()) {
        if (!n.IsScalar() || n.Scalar().empty()) r.Fail(n, what + ": name must be a string");
        k.name = n.Scalar();
    } else {
        k.name = file.stem().string() + "_" + RealSenseStreamName(stream);
    }
    return k;
}

}  // namespace

std::string RealSenseStreamName(RealSenseStream stream) {
    return stream == RealSenseStream::kColor ? "color" : "depth";
}

std::string DepthAlignmentName(DepthAlignment alignment) {
    return alignment == DepthAlignment::kAlignedToColor ? "aligned_to_color" : "depth";
}

Eigen::Isometry3d RealSenseCamera::DepthFromColor() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = color_in_depth_m;
    return t;
}

Eigen::Isometry3d RealSenseCamera::DepthFromRightImager() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = Eigen::Vector3d(baseline_m, 0, 0);
    return t;
}

std::vector<std::string> RealSenseCameraNames() {
    std::vector<std::string> names;
    for (const CameraFacts& c : Cameras()) names.emplace_back(c.name);
    return names;
}

std::vector<std::pair<int, int>> RealSenseResolutions() {
    return {{640, 480}, {848, 480}, {1280, 720}};
}

std::optional<RealSenseCamera> FindRealSenseCamera(std::string_view camera) {
    const CameraFacts* c = FindFacts(camera);
    if (c == nullptr) return std::nullopt;
    return MakeCamera(*c);
}

std::optional<CameraIntrinsics> FindRealSenseIntrinsics(std::string_view camera,
                                                        RealSenseStream stream, int width,
                                                        int height) {
    const CameraFacts* c = FindFacts(camera);
    if (c == nullptr || !Offered(width, height)) return std::nullopt;
    return MakeIntrinsics(*c, stream, width, height);
}

std::optional<RealSensePreset> FindRealSensePreset(std::string_view camera, int width, int height) {
    return FindRealSensePreset(camera, width, height, width, height);
}

std::optional<RealSensePreset> FindRealSensePreset(std::string_view camera, int color_width,
                                                   int color_height, int depth_width,
                                                   int depth_height) {
    const CameraFacts* c = FindFacts(camera);
    if (c == nullptr || !Offered(color_width, color_height) ||
        !Offered(depth_width, depth_height)) {
        return std::nullopt;
    }
    return RealSensePreset{MakeCamera(*c),
                           MakeIntrinsics(*c, RealSenseStream::kColor, color_width, color_height),
                           MakeIntrinsics(*c, RealSenseStream::kDepth, depth_width, depth_height)};
}

namespace {

// Unit-to-unit spread of one model's factory calibration, from docs/calibration-spread.md: a
// normal (mean, sd) per quantity, truncated at 3 sd. Pixel figures are at the colour stream's
// 1280x720 focal length and scale with the stream's.
struct CalibrationSpread {
    double fx_mean, fx_sd;        // fx / nominal - 1
    double fy_mean, fy_sd;        // fy / fx - 1: real units' fy follows fx closely
    double cx_mean_px, cx_sd_px;  // principal point - image centre
    double cy_mean_px, cy_sd_px;
    std::array<double, 5> coeff_mean, coeff_sd;
    Eigen::Vector3d offset_sd_m;  // colour imager's position about the nominal one
};

// D415/D435: 28 units' colour intrinsics, 8 units' depth-to-colour translations; every unit
// reports zero distortion. D455: 5 units' distortion and fy/fx; too few focal lengths to
// measure their spread, so the D435's stands in, centred on the nominal.
const CalibrationSpread& SpreadOf(const std::string& camera) {
    static const CalibrationSpread d4 = {.fx_mean = -0.0102, .fx_sd = 0.0071,
                                         .fy_mean = -0.00039, .fy_sd = 0.00087,
                                         .cx_mean_px = -0.27, .cx_sd_px = 7.78,
                                         .cy_mean_px = 4.47, .cy_sd_px = 8.46,
                                         .coeff_mean = {}, .coeff_sd = {},
                                         .offset_sd_m = {0.22e-3, 0.69e-3, 0.42e-3}};
    static const CalibrationSpread d455 = {.fx_mean = 0, .fx_sd = 0.0071,
                                           .fy_mean = -0.0011, .fy_sd = 0.0002,
                                           .cx_mean_px = 0, .cx_sd_px = 5,
                                           .cy_mean_px = 0, .cy_sd_px = 5,
                                           .coeff_mean = {-0.0556, 0.0649, 0.0002, 0.0002, -0.0207},
                                           .coeff_sd = {0.0012, 0.0031, 0.0004, 0.0004, 0.0011},
                                           .offset_sd_m = {0.22e-3, 0.69e-3, 0.42e-3}};
    return camera == "d455" ? d455 : d4;
}

double Draw(Rng& rng, double mean, double sd) {
    if (sd == 0) return mean;
    Scalar s{Scalar::Kind::kNormal, mean, sd, mean - 3 * sd, mean + 3 * sd};
    return s.Sample(rng);
}

}  // namespace

RealSensePreset DrawRealSenseUnit(const RealSensePreset& nominal, Rng& rng) {
    const CalibrationSpread& s = SpreadOf(nominal.camera.name);
    RealSensePreset unit = nominal;
    CameraIntrinsics& k = unit.color;
    const double px =
        nominal.color.fx /
        FindRealSenseIntrinsics(nominal.camera.name, RealSenseStream::kColor, 1280, 720)->fx;
    k.fx = nominal.color.fx * (1 + Draw(rng, s.fx_mean, s.fx_sd));
    k.fy = k.fx * (1 + Draw(rng, s.fy_mean, s.fy_sd));
    k.cx = nominal.color.cx + px * Draw(rng, s.cx_mean_px, s.cx_sd_px);
    k.cy = nominal.color.cy + px * Draw(rng, s.cy_mean_px, s.cy_sd_px);
    for (size_t i = 0; i < k.coeffs.size(); ++i) {
        k.coeffs[i] = Draw(rng, s.coeff_mean[i], s.coeff_sd[i]);
    }
    for (int i = 0; i < 3; ++i) unit.camera.color_in_depth_m[i] += Draw(rng, 0, s.offset_sd_m[i]);
    return unit;
}

std::optional<std::string> IntrinsicsProblem(const CameraIntrinsics& k) {
    if (k.width < 1 || k.height < 1 || k.width > kMaxImageSide || k.height > kMaxImageSide) {
        return "the image size " + std::to_string(k.width) + "x" + std::to_string(k.height) +
               " must lie in 1.." + std::to_string(kMaxImageSide) + " pixels per side (Mesa's OSMesa renders no larger image)";
    }
    if (!(std::isfinite(k.fx) && k.fx > 0)) return "fx must be a positive focal length in pixels";
    if (!(std::isfinite(k.fy) && k.fy > 0)) return "fy must be a positive focal length in pixels";
    if (!(std::isfinite(k.cx) && k.cx >= -0.5 && k.cx <= k.width - 0.5)) {
        return "the principal point's cx lies outside the image [-0.5, " + std::to_string(k.width) +
               " - 0.5]; a centred one is (width - 1) / 2";
    }
    if (!(std::isfinite(k.cy) && k.cy >= -0.5 && k.cy <= k.height - 0.5)) {
        return "the principal point's cy lies outside the image [-0.5, " +
               std::to_string(k.height) + " - 0.5]; a centred one is (height - 1) / 2";
    }
    for (double c : k.coeffs) {
        if (!std::isfinite(c)) return "the distortion coefficients must be finite numbers";
    }
    return DistortionProblem(k);
}

CameraIntrinsics ParseIntrinsics(const std::string& text, const std::filesystem::path& file,
                                 RealSenseStream stream) {
    const FileReader r(file);
    YAML::Node root;
    try {
        root = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
        ThrowAt({file.string(), e.mark.line + 1, e.mark.column + 1},
                "not a valid JSON or YAML intrinsics file: " + e.msg);
    }
    if (!root.IsMap()) {
        ThrowAt({file.string(), 0, 0},
                "an intrinsics file must be a map of rs2_intrinsics fields (width, height, ppx, "
                "ppy, fx, fy, model, coeffs), or of 'color' and 'depth' to such maps");
    }
    const YAML::Node color = r.Find(root, "color"), depth = r.Find(root, "depth");
    if (color.IsDefined() || depth.IsDefined()) {
        const YAML::Node chosen = stream == RealSenseStream::kColor ? color : depth;
        if (!chosen.IsDefined()) {
            r.Fail(root, "the file has no '" + RealSenseStreamName(stream) + "' intrinsics");
        }
        if (!chosen.IsMap()) {
            r.Fail(chosen, "'" + RealSenseStreamName(stream) +
                               "' must be a map of rs2_intrinsics fields (width, height, ppx, "
                               "ppy, fx, fy, model, coeffs)");
        }
        for (const auto& entry : root) {
            const std::string key = entry.first.IsScalar() ? Lower(entry.first.Scalar()) : "";
            if (key != "color" && key != "depth") {
                r.Fail(entry.first, "unknown key '" + entry.first.Scalar() +
                                        "' next to the streams (valid keys: color, depth)");
            }
        }
        return ReadStream(r, chosen, stream, file);
    }
    return ReadStream(r, root, stream, file);
}

CameraIntrinsics LoadIntrinsicsFile(const std::filesystem::path& file, RealSenseStream stream) {
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        ThrowBadInput(file.string() + ": cannot read the intrinsics file (does it exist?)");
    }
    std::ostringstream text;
    text << in.rdbuf();
    return ParseIntrinsics(text.str(), file, stream);
}

}  // namespace berrysynth::scene
