// The ray-cast pass (Embree 3): one ray through each pixel centre of the frame's camera gives
// the instance id and z-depth of the nearest surface, a shadow ray from that surface towards each
// light whether the light reaches it, and per-fruit unoccluded silhouettes.
// Units: metres. Sentinels: id 0 and depth 0 where a ray hits nothing.
#pragma once

#include <opencv2/core.hpp>
#include <memory>
#include <vector>

#include "renderer/antialias.h"
#include "renderer/rendered_frame.h"
#include "scene/frame.h"

namespace berrysynth::renderer {

class RayCaster {
public:
    explicit RayCaster(int threads);
    ~RayCaster();
    RayCaster(const RayCaster&) = delete;
    RayCaster& operator=(const RayCaster&) = delete;

    // Fills instance_ids (CV_16U) and depth_m (CV_32F) for the frame's pinhole camera, on
    // `threads` threads (0: the caster's own count).
    void Cast(const scene::FrameDescription& frame, cv::Mat& instance_ids, cv::Mat& depth_m, int threads = 0);
    // Cast() in two steps, for threads that join when they are free: Begin builds the frame's
    // top-level BVH and sizes the images (and, with `lit`, one CV_8U mask per light with
    // `shadows`, in order: 255 where the light reaches the surface seen through the pixel or
    // nothing is seen, 0 where a fruit, stalk or leaf shadows it); then any number of threads
    // call CastRows at once, each casting rows until none is left. The images are complete when
    // every CastRows call has returned. With `normals`, also CV_32FC3 unit shading normals in
    // camera coordinates (the mesh's vertex normals interpolated, turned to face the camera;
    // zero where nothing is hit).
    // With `lit` and `translucency` where the frame has a translucent instance
    // (scene::AnyTranslucent), a pixel that sees a translucent instance gets, in each light's
    // mask, the light's transmittance through that instance's own flesh, 255 exp(-d / 5 mm)
    // with d the length of the shadow ray inside it (its own body does not shadow it; anything
    // else does, fully), and `lit` gets one more CV_8U mask after the lights': 255 times the
    // translucency of the instance seen there, 0 where it is opaque or nothing is seen.
    // With `lit` and frame.quality.occlusion_rays > 0, `lit` ends with one more CV_8U mask: the
    // fraction (255 = all) of occlusion_rays cosine-weighted rays from the pixel's surface that
    // nothing stops within occlusion_radius_m, 255 where nothing is seen; FilterOcclusion then
    // averages its per-pixel patterns.
    void Begin(const scene::FrameDescription& frame, cv::Mat& instance_ids, cv::Mat& depth_m, std::vector<cv::Mat>* lit,
               cv::Mat* normals = nullptr, bool translucency = false);
    void CastRows();
    // Anti-aliasing's rays (ResolveCoverage), in two steps like Begin and CastRows:
    // BeginSubpixels sizes `hits` to n x n per pixel, then any number of threads call
    // CastSubpixels at once, each casting packets until none is left: what subpixel ray k of
    // n x n (SubpixelPosition) through each of `pixels` sees first in the last Begin() frame.
    // `pixels` and `hits` must outlive the calls.
    void BeginSubpixels(const std::vector<cv::Point>& pixels, int n, std::vector<SubpixelHit>& hits);
    void CastSubpixels();
    // Builds the asset's BVH now rather than at the first frame that casts it.
    void Prepare(const scene::Asset& asset);
    // The first hit of one ray from the camera centre along each unit direction (camera frame)
    // in the last Cast() frame (`frame`'s instances): the instance id (0 = none) and distance.
    std::vector<std::pair<uint16_t, double>> FirstHits(const scene::FrameDescription& frame,
                                                       const std::vector<Eigen::Vector3d>& directions);
    // The unoccluded silhouette of each annotated instance (scene::Annotated: fruit and
    // peduncles) of the last Cast() frame, in order.
    std::vector<Silhouette> Silhouettes(const scene::FrameDescription& frame);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Averages the ambient occlusion mask of `rays` rays a pixel (RayCaster::Begin) over a square of
// about 100 rays (5x5 pixels from 4 rays up, 7x7 from 2 or 3, 9x9 from 1), separably, counting
// only neighbours that see the same instance within 5 % of the pixel's depth, so that the
// per-pixel ray patterns blend into many times the rays while occlusion stays on its surface.
void FilterOcclusion(cv::Mat& occlusion, const cv::Mat& instance_ids, const cv::Mat& depth_m, int rays);

}  // namespace berrysynth::renderer
