#include "scene/spec/spec_keys.h"

#include "scene/camera.h"
#include "scene/error.h"
#include "scene/frame.h"
#include "scene/procedural/foliage.h"
#include "scene/spec/scene_spec.h"

namespace berrysynth::scene {
namespace {

using enum KeyType;

constexpr Range kImageSide{1, kMaxImageSide};
constexpr Range kTemperature{kMinTemperatureK, kMaxTemperatureK};
constexpr Range kFraction{0, 1};
constexpr Range kVariants{0, kMaxVariants};
constexpr Range kNonNegative{0, kUnbounded};

// Map, key, type, range, default. Within a map, rows keep the order in which messages list them.
constexpr Key kSpecKeys[] = {
    {"", "include", kPath},
    {"", "seed", kInteger, {0, 0x1p53}, "0"},  // 2^53: the largest integer a double holds exactly
    {"", "frames", kInteger, {1, kMaxFrames}, "1"},
    {"", "camera", kMap},
    {"", "background", kMap},
    {"", "ambient", kMap},
    {"", "lights", kList},
    {"", "fruit", kList},
    {"", "foliage", kList},
    {"", "scene_meshes", kList},
    {"", "sensor", kMap},
    {"", "output", kMap},
    {"", "render", kMap},

    {"camera", "intrinsics", kMap},
    {"camera", "preset", kMap},
    {"camera", "look_at", kMap},
    {"camera", "orbit", kMap},
    {"camera.intrinsics", "width", kInteger, kImageSide},
    {"camera.intrinsics", "height", kInteger, kImageSide},
    {"camera.intrinsics", "fx", kScalar},  // > 0 and >= 1, each checked with its own reason
    {"camera.intrinsics", "fy", kScalar},
    {"camera.intrinsics", "cx", kScalar},  // inside the image; default its centre
    {"camera.intrinsics", "cy", kScalar},
    {"camera.intrinsics", "distortion_model", kName, {}, "none"},
    {"camera.intrinsics", "distortion_coeffs", kNumbers, {}, "[0, 0, 0, 0, 0]"},
    {"camera.preset", "camera", kName},
    {"camera.preset", "width", kInteger, kImageSide},
    {"camera.preset", "height", kInteger, kImageSide},
    {"camera.preset", "units", kInteger, {0, kMaxVariants}},
    {"camera.look_at", "eye", kVector},
    {"camera.look_at", "target", kVector},
    {"camera.look_at", "up", kNumbers, {}, "[0, 0, 1]"},
    {"camera.orbit", "target", kVector},
    {"camera.orbit", "distance_m", kScalar, {1e-3, 1e3}},
    {"camera.orbit", "azimuth_deg", kScalar},
    {"camera.orbit", "elevation_deg", kScalar, {-89.9, 89.9}},
    {"camera.orbit", "roll_deg", kScalar, {}, "0"},

    // The default colours of background and ambient are linear constants in scene_spec.h: no
    // sRGB value written here would convert to them exactly.
    {"background", "color", kColor},
    {"background", "images", kPath},  // or a list of {folder, weight}
    {"background", "crop_scale", kScalar, {1, 100}, "1"},
    {"background", "crop_x", kScalar, kFraction, "0.5"},
    {"background", "crop_y", kScalar, kFraction, "0.5"},
    {"background", "flip_horizontal", kNumber, kFraction, "0"},
    {"background", "flip_vertical", kNumber, kFraction, "0"},
    {"background", "jitter", kMap},
    {"background", "ground", kMap},
    {"background.images[]", "folder", kPath},
    {"background.images[]", "weight", kNumber, {0, 1e6}, "1"},
    {"background.jitter", "brightness", kScalar, {0, 10}, "1"},
    {"background.jitter", "contrast", kScalar, {0, 10}, "1"},
    {"background.jitter", "saturation", kScalar, {0, 10}, "1"},
    {"background.jitter", "hue_deg", kScalar, {-180, 180}, "0"},
    {"background.ground", "material", kName, {}, "soil"},  // or {choice, weights}
    {"background.ground", "color", kColor},  // default: the material's
    {"background.ground", "texture", kName, {}, "procedural"},
    {"background.ground", "height_m", kNumber, {}, "0"},
    {"background.ground", "size_m", kNumber, {1e-3, 1e4}, "4"},
    {"background.ground.material", "choice", kList},
    {"background.ground.material", "weights", kNumbers, kNonNegative},
    {"ambient", "sky", kColor},
    {"ambient", "ground", kColor},
    {"ambient", "intensity", kScalar, {0, 1e3}, "1"},
    {"ambient", "environment", kMap},
    {"ambient.environment", "image", kPath},
    {"ambient.environment", "rotation_deg", kScalar, {-360, 360}, "0"},
    {"ambient.environment", "intensity", kScalar, {0, 1e3}, "1"},
    {"lights[]", "count", kScalar, {0, kMaxLights}, "1"},  // at most kMaxLights over all entries
    {"lights[]", "type", kName},  // or {choice, weights}
    {"lights[]", "direction", kVector},
    {"lights[]", "position", kVector},
    {"lights[]", "color", kColor, {}, "[1, 1, 1]"},
    {"lights[]", "temperature_k", kScalar, kTemperature},
    {"lights[]", "intensity", kScalar, {0, 1e6}, "1"},
    {"lights[]", "shadows", kBool, {}, "true"},
    {"lights[].type", "choice", kList},
    {"lights[].type", "weights", kNumbers, kNonNegative},

    {"sensor", "depth_noise", kName, {}, "none"},  // or {choice, weights}
    {"sensor", "depth_alignment", kName, {}, "aligned_to_color"},
    {"sensor", "color", kMap},
    {"sensor", "stereo", kMap},
    {"sensor.depth_noise", "choice", kList},
    {"sensor.depth_noise", "weights", kNumbers, kNonNegative},
    // The number keys in StereoSettings()' order (frame.h), their defaults StereoModel's.
    {"sensor.stereo", "subpixel_px", kScalar, {0, 10}, "0.08"},
    {"sensor.stereo", "disparity_step_px", kScalar, {0, 1}, "0.03125"},
    {"sensor.stereo", "disparity_shift_px", kScalar, {0, 511}, "0"},
    {"sensor.stereo", "max_range_m", kScalar, {0.01, 100}},  // default: the camera's
    {"sensor.stereo", "lr_tolerance_px", kScalar, {0, 100}, "1"},
    {"sensor.stereo", "edge_threshold_px", kScalar, {0, 100}, "1"},
    {"sensor.stereo", "edge_dropout_probability", kScalar, kFraction, "0.35"},
    {"sensor.stereo", "flying_pixel_probability", kScalar, kFraction, "0.25"},
    {"sensor.stereo", "speckle_dropout_probability", kScalar, kFraction, "0.003"},
    {"sensor.stereo", "dark_luma", kScalar, {0, 255}, "20"},
    {"sensor.stereo", "dark_dropout_probability", kScalar, kFraction, "0.3"},
    {"sensor.stereo", "dark_subpixel_factor", kScalar, {0, 100}, "2"},
    {"sensor.stereo", "specular_luma", kScalar, {0, 255}, "250"},
    {"sensor.stereo", "specular_dropout_probability", kScalar, kFraction, "0.5"},
    {"sensor.stereo", "specular_subpixel_factor", kScalar, {0, 100}, "3"},
    {"sensor.stereo", "emitter_power", kScalar, {0, 100}, "1"},
    {"sensor.stereo", "emitter_offset_x_m", kScalar, {-0.1, 0.1}, "0"},
    {"sensor.stereo", "emitter_offset_y_m", kScalar, {-0.1, 0.1}, "0"},
    {"sensor.stereo", "emitter_tilt_x_deg", kScalar, {-10, 10}, "0"},
    {"sensor.stereo", "emitter_tilt_y_deg", kScalar, {-10, 10}, "0"},
    {"sensor.stereo", "pattern_seed", kScalar, {0, 1e9}, "0"},
    {"sensor.stereo", "ir_exposure", kScalar, {0.01, 100}, "1"},
    {"sensor.stereo", "ir_full_well_e", kScalar, {0, 1e7}, "9000"},
    {"sensor.stereo", "ir_read_noise_e", kScalar, {0, 1e4}, "4"},
    {"sensor.stereo", "speckle_contrast", kScalar, kFraction, "0.2"},
    {"sensor.stereo", "block_size_px", kScalar, {1, 21}, "9"},
    {"sensor.stereo", "second_peak_threshold", kScalar, {0, 99}, "10"},
    {"sensor.stereo", "texture_difference_threshold", kScalar, {0, 255}, "6"},
    {"sensor.stereo", "texture_count_threshold", kScalar, {0, 441}, "2"},
    {"sensor.stereo", "score_threshold", kScalar, {0, 255}, "24"},
    {"sensor.stereo", "lr_agree_threshold", kScalar, {1, 128}, "1"},
    {"sensor.stereo", "invalid_band", kBool, {}, "true"},
    {"sensor.stereo", "occlusion", kBool, {}, "true"},
    {"render", "antialias", kInteger, {1, 4}, "1"},
    {"render", "ambient_occlusion", kMap},
    {"render.ambient_occlusion", "rays", kInteger, {0, 64}, "0"},
    {"render.ambient_occlusion", "radius_m", kNumber, {0.001, 10}, "0.1"},
    {"sensor.color", "exposure_ev", kScalar, {-10, 10}, "0"},
    {"sensor.color", "aperture_mm", kScalar, {0, 100}, "0"},
    {"sensor.color", "focus_distance_m", kScalar, {0.01, 1000}, "0.3"},
    {"sensor.color", "white_balance_k", kScalar, kTemperature, "6500"},
    {"sensor.color", "vignetting", kScalar, kFraction, "0"},
    {"sensor.color", "full_well_e", kScalar, {0, 1e7}, "0"},
    {"sensor.color", "read_noise_e", kScalar, {0, 1e4}, "0"},

    // kMaxFruitPerFrame bounds the count with a message of its own, after the count is read.
    {"fruit[]", "count", kScalar, kNonNegative, "1"},
    {"fruit[]", "mesh", kPath},  // or {choice, weights}
    {"fruit[]", "library", kPath},
    {"fruit[]", "stem", kNumbers},
    {"fruit[]", "tip", kNumbers},
    {"fruit[]", "scale", kNumber, {1e-6, 1e6}, "1"},
    {"fruit[]", "procedural", kMap},
    {"fruit[]", "position", kVector},  // or on_plants
    {"fruit[]", "direction", kVector, {}, "[0, 0, -1]"},
    {"fruit[]", "orientation", kMap},  // or uniform
    {"fruit[]", "spin_deg", kScalar, {}, "0"},
    {"fruit[]", "occlusion", kNumbers, kFraction},
    {"fruit[]", "material", kMap},
    {"fruit[].mesh", "choice", kList},
    {"fruit[].mesh", "weights", kNumbers, kNonNegative},
    {"fruit[].material", "color", kColor},  // default: the mesh file's
    {"fruit[].material", "tint", kColor, {}, "[1, 1, 1]"},
    {"fruit[].material", "roughness", kScalar, kFraction},  // default: the mesh file's
    {"fruit[].material", "specular", kScalar, kFraction},
    {"fruit[].material", "translucency", kScalar, kFraction, "0"},
    {"fruit[].procedural", "shape", kName, {}, "conical"},  // or {choice, weights}
    {"fruit[].procedural", "width_m", kScalar, {0.005, 0.1}, "0.03"},
    {"fruit[].procedural", "length_to_width", kScalar, {0.3, 4}},  // default: the shape's
    // Ranges as ValidateStrawberryParams checks them; left out, the shape's value (the doc says).
    {"fruit[].procedural", "widest_point", kScalar, {0.2, 0.9}},
    {"fruit[].procedural", "tip_exponent", kScalar, {1.05, 4}},
    {"fruit[].procedural", "shoulder_exponent", kScalar, {1.05, 8}},
    {"fruit[].procedural", "shoulder_plateau", kScalar, {0, 0.6}},
    {"fruit[].procedural", "calyx_cavity", kScalar, {0, 0.2}},
    {"fruit[].procedural", "neck_band", kScalar, {0, 0.3}},
    {"fruit[].procedural", "ellipticity", kScalar, {0, 0.3}},
    {"fruit[].procedural", "lobe_amplitude", kScalar, {0, 0.15}},
    {"fruit[].procedural", "noise_amplitude", kScalar, {0, 0.08}},
    {"fruit[].procedural", "ripeness", kScalar, kFraction, "0.85"},
    {"fruit[].procedural", "bend", kScalar, {-0.3, 0.3}, "0"},
    {"fruit[].procedural", "achene_count", kScalar, {0, 1000}, "220"},
    {"fruit[].procedural", "achene_insertion", kName},  // or {choice, weights}
    {"fruit[].procedural", "sepal_count", kScalar, {5, 12}},
    {"fruit[].procedural", "sepal_attitude", kName},  // or {choice, weights}
    {"fruit[].procedural", "calyx_ratio", kScalar, {0.3, 1.6}},
    {"fruit[].procedural", "calyx", kBool, {}, "true"},
    {"fruit[].procedural", "lod", kScalar, kFraction, "0.3"},
    {"fruit[].procedural", "peduncle", kBool, {}, "true"},
    {"fruit[].procedural", "peduncle_length_m", kScalar, {0, 0.3}},
    // The generator's radius is above 0; the loader's ranges are closed.
    {"fruit[].procedural", "peduncle_radius_m", kScalar, {1e-4, 0.005}},
    {"fruit[].procedural", "picking_offset_m", kScalar, {0, 0.3}, "0.01"},
    {"fruit[].procedural", "roughness", kScalar, kFraction},
    {"fruit[].procedural", "specular", kScalar, kFraction},
    {"fruit[].procedural", "translucency", kScalar, kFraction, "0"},
    {"fruit[].procedural", "notch", kScalar, {0, 0.1}, "0"},
    {"fruit[].procedural", "shoulder_tilt", kScalar, {0, 0.1}, "0"},
    {"fruit[].procedural", "tip_offset", kScalar, {0, 0.1}, "0"},
    {"fruit[].procedural", "hue_deg", kScalar, {-30, 30}, "0"},
    {"fruit[].procedural", "saturation", kScalar, {0, 2}, "1"},
    {"fruit[].procedural", "value", kScalar, {0, 2}, "1"},
    {"fruit[].procedural", "achene_darkening", kScalar, kFraction, "0.7"},
    {"fruit[].procedural", "variants", kInteger, kVariants, "0"},
    {"fruit[].procedural.shape", "choice", kList},
    {"fruit[].procedural.shape", "weights", kNumbers, kNonNegative},
    {"fruit[].procedural.achene_insertion", "choice", kList},
    {"fruit[].procedural.achene_insertion", "weights", kNumbers, kNonNegative},
    {"fruit[].procedural.sepal_attitude", "choice", kList},
    {"fruit[].procedural.sepal_attitude", "weights", kNumbers, kNonNegative},
    {"fruit[].orientation", "uniform", kMap},
    {"fruit[].orientation", "hanging", kMap},
    {"fruit[].orientation", "fixed", kVector},
    {"fruit[].orientation.uniform", "exclude", kList},
    {"fruit[].orientation.hanging", "spread_deg", kScalar, {0, 180}, "20"},
    {"fruit[].orientation.hanging", "exclude", kList},
    // Messages name an exclude region exclude[] wherever it stands.
    {"exclude[]", "azimuth_deg", kNumbers, {-180, 180}, "[-180, 180]"},
    {"exclude[]", "elevation_deg", kNumbers, {-90, 90}, "[-90, 90]"},

    {"foliage[]", "count", kScalar, {0, kMaxPlantsPerFrame}, "1"},
    {"foliage[]", "position", kVector},
    {"foliage[]", "yaw_deg", kScalar, {}, "{uniform: [0, 360]}"},
    {"foliage[]", "leaf_count", kScalar, {1, 64}, "20"},
    {"foliage[]", "leaflet_length_m", kScalar, {0.04, 0.09}, "0.065"},
    {"foliage[]", "lod", kScalar, kFraction, "0.5"},
    {"foliage[]", "truss_count", kScalar, {1, 16}, "10"},  // on_plants fruit need one
    {"foliage[]", "flowers", kScalar, {0, 16 * kFruitPerTruss}, "0"},  // at most the truss points
    // The loader checks that no max can be drawn below a min.
    {"foliage[]", "min_petiole_length_m", kScalar, {0.05, 0.25}, "0.08"},
    {"foliage[]", "max_petiole_length_m", kScalar, {0.05, 0.25}, "0.22"},
    {"foliage[]", "leaf_variation", kScalar, kFraction, "0.5"},
    {"foliage[]", "width_ratio", kScalar, {0.6, 0.85}, "0.72"},
    {"foliage[]", "teeth_per_side", kScalar, {8, 13}, "10"},
    {"foliage[]", "tooth_depth_ratio", kScalar, {0.02, 0.05}, "0.035"},
    {"foliage[]", "lateral_asymmetry", kScalar, {0, 0.3}, "0.15"},
    {"foliage[]", "midrib_fold_deg", kScalar, {0, 35}, "20"},
    {"foliage[]", "droop_rad", kScalar, {0, 0.6}, "0.25"},
    {"foliage[]", "cupping", kScalar, {0, 0.25}, "0.08"},
    {"foliage[]", "color_variation", kScalar, kFraction, "0.5"},
    {"foliage[]", "yellowing", kScalar, kFraction, "0"},
    {"foliage[]", "senescence", kScalar, kFraction, "0"},
    {"foliage[]", "hue_deg", kScalar, {-30, 30}, "0"},
    {"foliage[]", "value", kScalar, {0, 2}, "1"},
    {"foliage[]", "stipules", kBool, {}, "false"},
    {"foliage[]", "roughness", kScalar, kFraction},  // default: the generator's
    {"foliage[]", "specular", kScalar, kFraction},
    {"foliage[]", "variants", kInteger, kVariants, "8"},
    {"foliage[]", "leaves", kName, {}, "geometry"},
    {"foliage[]", "mesh", kPath},
    {"foliage[]", "scale", kNumber, {1e-6, 1e6}, "1"},
    {"foliage[]", "up_axis", kName, {}, "z"},
    {"foliage[]", "truss_points", kList},  // each [x, y, z], mesh coordinates

    {"scene_meshes[]", "mesh", kPath},
    {"scene_meshes[]", "scale", kNumber, {1e-6, 1e6}, "1"},
    {"scene_meshes[]", "up_axis", kName, {}, "z"},
    {"scene_meshes[]", "position", kNumbers, {}, "[0, 0, 0]"},
    {"scene_meshes[]", "rotation_deg", kNumbers, {}, "[0, 0, 0]"},
    {"scene_meshes[]", "category", kName, {}, "other"},
    {"scene_meshes[]", "nodes", kName, {}, "merged"},

    {"output", "image_format", kName, {}, "png"},
    {"output", "jpeg_quality", kInteger, {1, 100}, "95"},
    {"output", "ir_images", kBool, {}, "false"},
};

// A normal's min and max, and a choice's values, lie in the range of the key that they stand at.
constexpr Key kScalarKeys[] = {
    {"", "uniform", kNumbers},
    {"", "normal", kMap},
    {"", "log_uniform", kNumbers},
    {"", "choice", kNumbers},
    {"", "weights", kNumbers, kNonNegative},
    {"normal", "mean", kNumber},
    {"normal", "std", kNumber, kNonNegative},
    {"normal", "min", kNumber},
    {"normal", "max", kNumber},
};

// A jitter of the base colour in HSV (scene/color.h): the hue's shift wraps around, so a half
// turn either way reaches every hue; the factors' bound of 10 is our choice (a factor of 10
// saturates any colour that has some).
constexpr Key kColorKeys[] = {
    {"", "base", kList},
    {"", "hue_deg", kScalar, {-180, 180}, "0"},
    {"", "saturation", kScalar, {0, 10}, "1"},
    {"", "value", kScalar, {0, 10}, "1"},
};

constexpr Key kSweepKeys[] = {
    {"", "base", kPath},
    {"", "grid", kMap},
    {"", "points", kList},
};

}  // namespace

std::span<const Key> SpecKeys() { return kSpecKeys; }
std::span<const Key> ScalarKeys() { return kScalarKeys; }
std::span<const Key> ColorKeys() { return kColorKeys; }
std::span<const Key> SweepKeys() { return kSweepKeys; }

std::vector<std::string> KeyNames(std::span<const Key> table, std::string_view map) {
    std::vector<std::string> names;
    for (const Key& key : table) {
        if (key.map == map) names.emplace_back(key.name);
    }
    BERRYSYNTH_CHECK(!names.empty());
    return names;
}

const Key& FindKey(std::span<const Key> table, std::string_view map, std::string_view name) {
    for (const Key& key : table) {
        if (key.map == map && key.name == name) return key;
    }
    const std::string missing = "the key table has " + std::string(map) + " " + std::string(name);
    CheckFailed(missing.c_str(), __FILE__, __LINE__);
}

std::string KeyPath(const Key& key) {
    const std::string name(key.name);
    return key.map.empty() ? name : std::string(key.map) + "." + name;
}

}  // namespace berrysynth::scene
