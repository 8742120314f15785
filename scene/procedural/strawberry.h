// Procedural strawberry: a deformed surface of revolution with achenes, a calyx of sepals and a
// peduncle, after reference/strawberry.md section 2.
//
// Output frame (metres): the stem point (calyx centre, where sepals and peduncle attach) is the
// origin and, before bend, the tip is at (0, 0, -length) with length = length_to_width * width_m,
// so stem_to_tip is -Z. The shoulders rise above the stem point by the calyx cavity depth, because
// the calyx sits in a depression. Bend swings the tip sideways (the stem stays at the origin); the
// fruit is then rescaled along and across its stem-tip axis so that |tip - stem| = length and the
// body's width is width_m exactly. DATASET.md's fruit model frame (+Z = stem to tip, origin at the
// bounding-box centre) is a different frame: convert where a BOP model is written.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scene/mesh.h"

namespace berrysynth::scene {

// Predominant fruit shape (UPOV TG/22 states; "oblate" stands for reniform/oblate). A label: the
// geometry follows the continuous fields of StrawberryParams, which DefaultStrawberry fills in.
enum class StrawberryShape {
    kConical,
    kLongConical,
    kGlobose,
    kCordate,
    kBiconical,
    kWedged,
    kOvoid,
    kOblate,
};
inline constexpr std::array<StrawberryShape, 8> kStrawberryShapes = {
    StrawberryShape::kConical, StrawberryShape::kLongConical, StrawberryShape::kGlobose,
    StrawberryShape::kCordate, StrawberryShape::kBiconical,   StrawberryShape::kWedged,
    StrawberryShape::kOvoid,   StrawberryShape::kOblate,
};

enum class AcheneInsertion { kSunken, kLevel, kRaised };
enum class SepalAttitude { kClasping, kSpreading, kReflexed };

// "conical", "long_conical", "globose", "cordate", "biconical", "wedged", "ovoid", "oblate".
std::string ShapeName(StrawberryShape shape);
std::optional<StrawberryShape> ParseShape(std::string_view name);
// "sunken", "level", "raised".
std::string AcheneInsertionName(AcheneInsertion insertion);
std::optional<AcheneInsertion> ParseAcheneInsertion(std::string_view name);
// "clasping", "spreading", "reflexed".
std::string SepalAttitudeName(SepalAttitude attitude);
std::optional<SepalAttitude> ParseSepalAttitude(std::string_view name);

// Ripeness stage of a value in [0, 1], split halfway between the stage anchors
// green 0, white 0.35, turning 0.6, red 0.85, dark red 1: "green", "white", "turning", "red",
// "dark_red".
std::string RipenessName(double ripeness);

// Every field is validated by ValidateStrawberryParams; brackets give the allowed range.
// Defaults are the conical preset. Fractions of "length" are of length_to_width * width_m.
struct StrawberryParams {
    StrawberryShape shape = StrawberryShape::kConical;  // a label only

    // Body's largest diameter across the stem-tip axis, (0, 0.2] m; typical 0.020-0.045.
    double width_m = 0.030;
    // |tip - stem| / width_m [0.3, 4].
    double length_to_width = 1.1;
    // t_w: height of the widest section above the tip / length [0.2, 0.9].
    double widest_point = 0.70;
    // a [1.05, 4]: 1.2-1.6 a pointed conic, 2 a round tip.
    double tip_exponent = 1.45;
    // b [1.05, 8]: 2 a rounded shoulder, 4-6 a square ("wedged") one.
    double shoulder_exponent = 2.5;
    // Radius of the flat top around the calyx / fruit radius [0, 0.6].
    double shoulder_plateau = 0.1;
    // Depth of the calyx depression / length [0, 0.2], at most 0.6 x the depression's radius
    // (0.35-0.8 x the fruit radius), so it stays a bowl on long berries.
    double calyx_cavity = 0.04;
    // Achene-free band below the shoulder top / length [0, 0.3].
    double neck_band = 0.08;
    // e in r * (1 + e cos 2(phi - phi_e)) [0, 0.3]: an elliptic cross-section.
    double ellipticity = 0.05;
    // Largest relative amplitude of the 1-, 2- and 3-fold lobes near the widest point [0, 0.15].
    double lobe_amplitude = 0.02;
    // beta [-0.3, 0.3]: the tip swings sideways by about beta * length.
    double bend = 0.0;
    // Relative radial fBm roughness [0, 0.08].
    double noise_amplitude = 0.015;
    // Shape features of reference/strawberry.md 2.1-2.2, each 0 by default (none), at a random
    // azimuth each. Notch [0, 0.1]: depth of the cordate's top cleft / length, a groove across
    // the shoulders through the calyx that leaves two shoulder lobes. Shoulder tilt [0, 0.1]:
    // gamma in z += gamma r cos(phi - phi_g), one shoulder higher. Tip offset [0, 0.1]: the tip
    // pushed sideways by this times the fruit radius (the body below the widest point follows).
    double notch = 0.0;
    double shoulder_tilt = 0.0;
    double tip_offset = 0.0;
    // Exact number of achenes [0, 1000].
    int achene_count = 220;
    AcheneInsertion achene_insertion = AcheneInsertion::kSunken;
    // [5, 12]; 8 or more form two whorls (sepals and the shorter epicalyx).
    int sepal_count = 10;
    SepalAttitude sepal_attitude = SepalAttitude::kSpreading;
    // Calyx radius / fruit radius [0.3, 1.6].
    double calyx_ratio = 1.0;
    // false: no sepals, a bare body (as many downloaded berry meshes come); sepal_count,
    // sepal_attitude and calyx_ratio then shape nothing.
    bool calyx = true;
    // [0, 1]: 0 green, 0.35 white, 0.6 turning, 0.85 red, 1 dark red.
    double ripeness = 0.85;
    // The skin's colour varies around the ripeness colour as scene::JitterHsv (scene/color.h)
    // says: hue turned by hue_deg [-30, 30], saturation and value multiplied by their factors
    // [0, 2]. Achenes darken toward red-brown by up to achene_darkening [0, 1] of the way on a
    // ripe berry (each achene draws its own share), as they do in the sun.
    double hue_deg = 0.0;
    double saturation = 1.0;
    double value = 1.0;
    double achene_darkening = 0.7;
    // [0, 0.3] m; 0: no peduncle (an empty mesh).
    double peduncle_length_m = 0.04;
    // (0, 0.005] m.
    double peduncle_radius_m = 0.0012;
    // The fruit mesh's Material (berry, achenes and sepals): GGX roughness [0, 1] and
    // reflectance at normal incidence [0, 1].
    double roughness = 0.3;
    double specular = 0.05;
    // [0, 1]: about 4k fruit triangles at 0, 17k at 0.5, 31k at 1 (with 220 achenes).
    double lod = 0.5;
    // Every random choice (phases, jitter, sepals, stalk) derives from it.
    uint64_t seed = 1;
};

// Typical values of each class (reference/strawberry.md, table in 2.1), seed 1, lod 0.5.
StrawberryParams DefaultStrawberry(StrawberryShape shape);

// Throws berrysynth::Error (bad input) naming the first field that is NaN or out of range.
void ValidateStrawberryParams(const StrawberryParams& params);

struct Strawberry {
    // Glossy berry: the body (one closed, outward-oriented surface) first, then one closed
    // ellipsoid per achene, then one closed thin shell per sepal. Colours are linear RGB.
    Mesh fruit;
    // The fruit stalk, a closed tube from inside the calyx upward; empty if peduncle_length_m = 0.
    Mesh peduncle;
    // Its axis from where it leaves the calyx (peduncle_length_m from the end) to its far end,
    // 33 points equally spaced in arc length; empty without a stalk.
    std::vector<Eigen::Vector3f> peduncle_centreline;
    Eigen::Vector3f stem = Eigen::Vector3f::Zero();  // calyx centre, a vertex of the body
    Eigen::Vector3f tip = Eigen::Vector3f::Zero();   // apex, a vertex of the body

    // The body is fruit.positions[0, body_vertex_count) and fruit.triangles[0,
    // body_triangle_count).
    int body_vertex_count = 0;
    int body_triangle_count = 0;
    std::vector<Eigen::Vector3f> achene_centres;  // one per achene, same frame as the meshes
};

// Deterministic for equal params (same seed, same build). Throws like ValidateStrawberryParams.
Strawberry GenerateStrawberry(const StrawberryParams& params);

}  // namespace berrysynth::scene
