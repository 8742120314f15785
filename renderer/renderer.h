// Renders a frame description into pixel-aligned buffers: raster colour (OSMesa) and the
// ray-cast instance map and depth (Embree) from the same camera, the colour shadowed by
// ray-cast shadow rays. A camera with lens distortion
// is rendered through renderer/distortion.h (a covering pinhole, then resampled); a frame with
// stereo_depth gets its depth measured from the depth imager's pose by renderer/stereo_depth.h
// and, unless the frame asks for the raw depth stream, aligned to the colour grid
// (renderer/depth_align.h). A frame with color_sensor gets its vignetting and noise last, on
// the final colour image (renderer/color_sensor.h).
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "renderer/rendered_frame.h"
#include "scene/frame.h"

namespace berrysynth::renderer {

class GlContext;
class Rasterizer;
class RayCaster;
class DistortionResampler;
struct DotPattern;
class Worker;

class Renderer {
public:
    explicit Renderer(int threads);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Not thread-safe: one Renderer per thread (it owns a GL context). `reuse`: an earlier
    // frame's buffers, done with, whose images the raster and the ray cast fill again when their
    // sizes match. Only pinhole frames use them: a distorted camera's images come out of the
    // resampler, and stereo depth is measured into a new image.
    RenderedFrame Render(const scene::FrameDescription& frame, RenderedFrame reuse = {});
    // Uploads the meshes and builds the BVHs of assets that frames will draw (a run's variants),
    // so that this one-off work is done before the first frame instead of in the first frames.
    void Prepare(const std::vector<std::shared_ptr<const scene::Asset>>& assets);

private:
    RenderedFrame RenderPinhole(const scene::FrameDescription& frame, RenderedFrame reuse);
    RenderedFrame RenderThroughLens(const scene::FrameDescription& frame);
    // RenderedFrame::keypoint_hits, from the scene of the last cast (the whole colour-camera
    // frame's: DrawAndCast's `labels`).
    std::vector<std::vector<KeypointHit>> CastKeypoints(const scene::FrameDescription& frame);
    // Raster and ray cast of a pinhole frame at once (the cast and its shadow rays on a second
    // thread beside the geometry pass), then `labels` (when given: keypoint rays and
    // silhouettes) on the cast's thread beside the lighting pass.
    RenderedFrame DrawAndCast(const scene::FrameDescription& frame,
                              const std::function<void(RenderedFrame&)>& labels, RenderedFrame reuse = {});
    // The instance ids and depth of `frame` alone (no shadow rays), cast on this thread and the
    // worker.
    void CastBeside(const scene::FrameDescription& frame, cv::Mat& instance_ids, cv::Mat& depth_m);
    // The depth image of a frame with stereo_depth, given its render so far (its colour image
    // before the colour sensor's noise; the IR pair lands there): on the colour grid, or the
    // depth stream's.
    cv::Mat MeasureStereoDepth(const scene::FrameDescription& frame, RenderedFrame& out);
    // Active stereo (renderer/active_stereo.h) from the depth imager's frame: depth on its grid.
    cv::Mat MeasureActiveStereo(const scene::FrameDescription& depth_frame,
                                const scene::FrameDescription::StereoDepth& stereo, uint64_t seed, RenderedFrame& out);

    std::unique_ptr<GlContext> context_;
    std::unique_ptr<Rasterizer> rasterizer_;
    std::unique_ptr<RayCaster> ray_caster_;
    // The thread that the ray cast runs on beside the raster: one for the renderer's life, so a
    // frame starts no thread (nor a new allocator arena).
    std::unique_ptr<Worker> worker_;
    std::vector<cv::Mat> lit_;  // the shadow masks of the frame being drawn (RayCaster::Begin)
    // The last distorted camera's resampling maps (far dearer to build than to apply; a run has
    // one camera per thread, and one Renderer per thread).
    std::unique_ptr<DistortionResampler> lens_;
    std::unique_ptr<DotPattern> pattern_;  // the last active-stereo frame's projector pattern
};

}  // namespace berrysynth::renderer
