#include "renderer/renderer.h"

#include <chrono>

#include "renderer/gl_context.h"
#include "renderer/rasterizer.h"
#include "renderer/ray_caster.h"
#include "renderer/stereo_depth.h"
#include "scene/error.h"

namespace berrysynth::renderer {
namespace {

// Runs f and adds its wall-clock milliseconds to `ms`.
template <typename F>
void Timed(double& ms, F&& f) {
    const auto start = std::chrono::steady_clock::now();
    f();
    ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

Renderer::Renderer(int threads)
    : context_(std::make_unique<GlContext>(threads)),
      rasterizer_(std::make_unique<Rasterizer>(*context_)),
      ray_caster_(std::make_unique<RayCaster>(threads)) {}

Renderer::~Renderer() = default;

RenderedFrame Renderer::Render(const scene::FrameDescription& frame) {
    BERRYSYNTH_CHECK(frame.camera.width > 0 && frame.camera.height > 0);
    RenderedFrame out;
    StageTimes& t = out.times;
    Timed(t.raster_ms, [&] { rasterizer_->Draw(frame, out.color_bgr, out.raster_depth_m); });
    Timed(t.ray_cast_ms, [&] { ray_caster_->Cast(frame, out.instance_ids, out.depth_m); });
    t.bvh_ms = ray_caster_->last_build_ms();
    t.ray_cast_ms -= t.bvh_ms;
    if (frame.stereo_depth) {
        // The depth is modelled as the colour imager's own stereo pair (an aligned stream): the
        // depth-colour offset of the unit is not applied yet.
        Timed(t.sensor_ms, [&] {
            out.depth_m = SimulateStereoDepth(*ray_caster_, frame, out.depth_m, out.color_bgr,
                                              StereoDepthParams::ForRealSense(*frame.stereo_depth, frame.camera), frame.seed)
                              .depth_m;
        });
    }
    Timed(t.silhouettes_ms, [&] { out.silhouettes = ray_caster_->FruitSilhouettes(frame); });
    return out;
}

}  // namespace berrysynth::renderer
