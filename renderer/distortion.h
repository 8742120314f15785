// Lens distortion for pinhole-rendered buffers, keeping pixels and labels consistent.
//
// Neither the raster pass nor the ray cast knows distortion: they render a zero-distortion
// camera that shares the distorted camera's optical centre and orientation but sees a little
// more (CoveringPinhole). Each output pixel (u, v) of the distorted camera then looks up where
// its ray, distorted.Unproject(u, v), lands in that pinhole image: colour is interpolated
// bilinearly, depth and instance ids are taken from the nearest pinhole pixel (an id is a label,
// never a value to blend; a blended depth would be a point on no surface). z-depth needs no
// conversion: both cameras share the optical axis.
//
// A keypoint therefore lands where CameraIntrinsics::Project (distortion applied) puts it, and
// instances/*.png, masks and boxes all come from the resampled id map.
//
// Renderer::Render does this for every camera with distortion, once per camera for the maps
// (the expensive part) and then per frame:
//
//   const DistortionResampler lens(spec_camera);               // spec_camera has distortion
//   FrameDescription pinhole_frame = frame;                    // frame.camera == spec_camera
//   pinhole_frame.camera = lens.pinhole();
//   RenderedFrame out = lens.Apply(<pinhole_frame rendered>);
//   out.silhouettes = lens.Silhouettes(ray_caster, pinhole_frame);
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "renderer/rendered_frame.h"
#include "scene/camera.h"
#include "scene/frame.h"

namespace berrysynth::renderer {

class RayCaster;

// A zero-distortion camera on the same optical axis whose pixel centres cover every ray of
// `distorted`'s image with a pixel to spare on each side (so that bilinear sampling never leaves
// it), at `oversample` times the focal lengths. Nearest lookup misplaces a label by up to half a
// pinhole pixel, so 2 keeps ids within a quarter of an output pixel of their rays at four times
// the render cost. For a camera without distortion: the same camera, model set to kNone.
constexpr int kDefaultOversample = 2;
scene::CameraIntrinsics CoveringPinhole(const scene::CameraIntrinsics& distorted,
                                        int oversample = kDefaultOversample);

class DistortionResampler {
  public:
    // `distorted` must pass scene::IntrinsicsProblem (it must not fold).
    explicit DistortionResampler(const scene::CameraIntrinsics& distorted,
                                 int oversample = kDefaultOversample);

    const scene::CameraIntrinsics& pinhole() const { return pinhole_; }
    const scene::CameraIntrinsics& distorted() const { return distorted_; }

    // Resamples colour (bilinear), depth_m, raster_depth_m and instance_ids (nearest) of a frame
    // rendered with pinhole(). `silhouettes` comes back empty: they are pixel counts of the
    // unoccluded instances, which only a cast can redo (Silhouettes below).
    RenderedFrame Apply(const RenderedFrame& pinhole_frame) const;

    // The unoccluded silhouette of every annotated instance (scene::Annotated: fruit and
    // peduncles) in the distorted image, in instance order, computed exactly like the id map (a
    // pinhole cast of that instance alone, nearest lookup), so its visible pixels are always a
    // subset of its silhouette. `pinhole_frame` is the
    // frame rendered with camera pinhole().
    std::vector<Silhouette> Silhouettes(RayCaster& caster,
                                             const scene::FrameDescription& pinhole_frame) const;

    // Where output pixel (u, v) samples the pinhole image (pinhole pixel coordinates).
    cv::Point2f PinholePosition(int u, int v) const { return map_.at<cv::Point2f>(v, u); }

  private:
    scene::CameraIntrinsics distorted_;
    scene::CameraIntrinsics pinhole_;
    cv::Mat map_;      // CV_32FC2, distorted size: pinhole position of each output pixel
    cv::Mat nearest_;  // CV_32S, distorted size: row-major index of the nearest pinhole pixel
};

}  // namespace berrysynth::renderer
