// `sensor` (depth model, depth alignment, the colour camera's response), `output` and `render`.
#include <algorithm>
#include <iterator>

#include "scene/frame.h"
#include "scene/spec/spec_sections.h"

namespace berrysynth::scene {
namespace {

ColorSensorSpec ReadColorSensor(const SpecReader& r, const YAML::Node& node) {
    const SpecMap m(r, node, "sensor.color");
    ColorSensorSpec c;
    c.loc = m.Loc();
    c.exposure_ev = m.Distribution("exposure_ev");
    c.white_balance_k = m.Distribution("white_balance_k");
    c.vignetting = m.Distribution("vignetting");
    c.full_well_e = m.Distribution("full_well_e");
    c.read_noise_e = m.Distribution("read_noise_e");
    c.aperture_mm = m.Distribution("aperture_mm");
    c.focus_distance_m = m.Distribution("focus_distance_m");
    if (c.read_noise_e.Highest() > 0 && c.full_well_e.Lowest() <= 0) {
        r.Fail(m.Given("read_noise_e"),
               "sensor.color.read_noise_e needs full_well_e above 0 in every frame (the noise is "
               "counted in electrons of a full well); set full_well_e, e.g. 6000");
    }
    return c;
}

StereoSpec ReadStereo(const SpecReader& r, const YAML::Node& node) {
    const SpecMap m(r, node, "sensor.stereo");
    StereoSpec s;
    for (const StereoSetting& setting : StereoSettings()) {
        s.settings.push_back(m.Value(setting.key) ? std::optional(m.Distribution(setting.key))
                                                  : std::nullopt);
    }
    s.invalid_band = m.Bool("invalid_band");
    s.occlusion = m.Bool("occlusion");
    return s;
}

}  // namespace

SensorSpec ReadSensor(const SpecReader& r, const YAML::Node& node) {
    const SpecMap m(r, node, "sensor");
    SensorSpec s;
    if (const YAML::Node color = m.Given("color")) s.color = ReadColorSensor(r, color);
    s.loc = m.Loc();
    s.depth_model = m.NameIndex("depth_noise", kDepthModelNames);
    s.stereo_depth = s.depth_model.Highest() >= kRealSenseDepthModel;
    s.stereo = ReadStereo(r, m.Given("stereo"));
    const std::string alignment = m.String("depth_alignment");
    if (alignment != "aligned_to_color" && alignment != "depth") {
        r.Fail(m.Given("depth_alignment"),
               "sensor.depth_alignment must be aligned_to_color or depth");
    }
    s.depth_alignment =
        alignment == "depth" ? DepthAlignment::kDepth : DepthAlignment::kAlignedToColor;
    if (const YAML::Node given = m.Given("depth_alignment")) s.alignment_loc = r.Loc(given);
    return s;
}

OutputSpec ReadOutput(const SpecReader& r, const YAML::Node& node) {
    const SpecMap m(r, node, "output");
    OutputSpec o;
    o.image_format = m.String("image_format");
    if (o.image_format != "png" && o.image_format != "jpg") {
        r.Fail(m.Given("image_format"), "output.image_format must be png or jpg");
    }
    o.jpeg_quality = static_cast<int>(m.Integer("jpeg_quality"));
    o.ir_images = m.Bool("ir_images");
    if (const YAML::Node given = m.Given("ir_images")) o.ir_images_loc = r.Loc(given);
    return o;
}

RenderQuality ReadRender(const SpecReader& r, const YAML::Node& node) {
    const SpecMap m(r, node, "render");
    RenderQuality s;
    s.antialias = static_cast<int>(m.Integer("antialias"));
    const YAML::Node occlusion_node = m.Given("ambient_occlusion");  // SpecMap keeps a reference
    const SpecMap occlusion(r, occlusion_node, "render.ambient_occlusion");
    s.occlusion_rays = static_cast<int>(occlusion.Integer("rays"));
    s.occlusion_radius_m = occlusion.Number("radius_m");
    return s;
}

}  // namespace berrysynth::scene
