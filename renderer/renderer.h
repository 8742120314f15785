// Renders a frame description into pixel-aligned buffers: raster colour (OSMesa) and the
// ray-cast instance map and depth (Embree) from the same camera.
#pragma once

#include <memory>

#include "renderer/rendered_frame.h"
#include "scene/frame.h"

namespace berrysynth::renderer {

class GlContext;
class Rasterizer;
class RayCaster;

class Renderer {
public:
    explicit Renderer(int threads);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Not thread-safe: one Renderer per thread (it owns a GL context).
    RenderedFrame Render(const scene::FrameDescription& frame);

private:
    std::unique_ptr<GlContext> context_;
    std::unique_ptr<Rasterizer> rasterizer_;
    std::unique_ptr<RayCaster> ray_caster_;
};

}  // namespace berrysynth::renderer
