// The raster pass: shaded colour and z-depth of a frame, drawn with OpenGL 4.5 core and
// shadowed where the ray cast says.
// Meshes are uploaded once per asset and drawn per instance.
#pragma once

#include <opencv2/core.hpp>
#include <memory>
#include <vector>

#include "scene/frame.h"

namespace berrysynth::renderer {

class GlContext;

class Rasterizer {
public:
    explicit Rasterizer(GlContext& context);
    ~Rasterizer();
    Rasterizer(const Rasterizer&) = delete;
    Rasterizer& operator=(const Rasterizer&) = delete;

    // A frame in two steps: the geometry pass, then, with the ray cast's shadow masks
    // (RayCaster::Begin: a CV_8U image per light with `shadows`, in order, then the ambient
    // occlusion's with frame.quality.occlusion_rays), the lighting pass. Shade fills color_bgr
    // (CV_8UC3 sRGB; or CV_32FC3 linear light, unclipped, where the frame's colour sensor acts on
    // the light: ApplyColorSensor's input) and depth_m (CV_32F, 0 where nothing was drawn),
    // reusing their storage when the size and type are unchanged; one sample at each pixel
    // centre (anti-aliasing follows: renderer/antialias.h).
    void DrawGeometry(const scene::FrameDescription& frame);
    void Shade(const scene::FrameDescription& frame, const std::vector<cv::Mat>& lit, cv::Mat& color_bgr, cv::Mat& depth_m);
    // Uploads the asset's mesh now rather than at the first frame that draws it.
    void Prepare(const scene::Asset& asset);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace berrysynth::renderer
