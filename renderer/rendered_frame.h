// What the renderer hands to the exporters: pixel-aligned buffers of one frame.
#pragma once

#include <opencv2/core.hpp>
#include <array>
#include <cstdint>
#include <vector>

namespace berrysynth::renderer {

// An instance's unoccluded silhouette inside the image (for bbox_amodal, visib_fract and the
// BOP export's amodal masks).
struct Silhouette {
    uint16_t instance_id = 0;
    int64_t pixel_count = 0;
    cv::Rect bbox;  // empty when the silhouette misses the image
    cv::Mat mask;   // CV_8U of bbox's size: 1 where the fruit alone covers the pixel
};

// The first surface met by the ray from the camera centre towards a keypoint (DATASET.md's
// geometric keypoint flags; Renderer::CastKeypoints says how it is cast).
struct KeypointHit {
    uint16_t instance_id = 0;  // 0: nothing met, or the keypoint projects outside the image
    double hit_m = 0;          // distance from the camera centre to the surface, along the ray
    double point_m = 0;        // the keypoint's own distance along the ray
};

// Wall-clock milliseconds of one frame's stages, for `berrysynth bench`.
struct StageTimes {
    double sample_ms = 0;       // scene::SampleFrame, procedural mesh generation included
    double bvh_ms = 0;          // Embree: new bottom-level BVHs and the frame's top level
    double raster_ms = 0;       // OSMesa colour and depth, mesh uploads included
    double ray_cast_ms = 0;     // primary rays: instance ids and depth
    double silhouettes_ms = 0;  // unoccluded silhouettes of fruit and peduncles, keypoint rays
    double sensor_ms = 0;       // lens distortion resampling; the stereo depth models with their
                                // imagers' ray casts (active stereo: the IR pair and the
                                // matching) and the alignment to the colour grid;
                                // the colour sensor's vignetting and noise
    double annotate_ms = 0;     // masks, RLE, labels
    double encode_ms = 0;       // PNG / JPEG encoding
    double write_ms = 0;        // files and the frame's journal record
    int64_t triangles = 0;      // drawn: the triangles of all the frame's instances
    double rss_mib = 0;         // the process's resident memory once the frame was committed
};

struct RenderedFrame {
    cv::Mat color_bgr;      // CV_8UC3, sRGB, OpenCV's BGR order (what imwrite expects)
    cv::Mat depth_m;        // CV_32F, z along the optical axis, 0 = nothing: the ray cast, or
                            // the stereo model's (on the depth stream's own grid when the
                            // frame asks for depth_alignment: depth)
    cv::Mat instance_ids;   // CV_16U, from the ray cast; 0 = nothing
    cv::Mat raster_depth_m; // CV_32F, z from the raster pass (the RGB's own depth); 0 = nothing
    cv::Mat ir_left, ir_right;  // CV_8U, active stereo's IR pair on the depth stream's grid
                                // (renderer/active_stereo.h); empty for the other models
    // One per annotated instance (scene::Annotated: fruit and peduncles), in instance order; the
    // hits in scene::ModelKeypoints' order.
    std::vector<Silhouette> silhouettes;
    std::vector<std::vector<KeypointHit>> keypoint_hits;
    StageTimes times;
};

}  // namespace berrysynth::renderer
