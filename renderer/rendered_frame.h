// What the renderer hands to the exporters: pixel-aligned buffers of one frame.
#pragma once

#include <opencv2/core.hpp>
#include <cstdint>
#include <vector>

namespace berrysynth::renderer {

// An instance's unoccluded silhouette inside the image (for bbox_amodal and visib_fract).
struct Silhouette {
    uint16_t instance_id = 0;
    int64_t pixel_count = 0;
    cv::Rect bbox;  // empty when the silhouette misses the image
};

struct RenderedFrame {
    cv::Mat color_bgr;      // CV_8UC3, sRGB, OpenCV's BGR order (what imwrite expects)
    cv::Mat depth_m;        // CV_32F, z along the optical axis from the ray cast; 0 = nothing
    cv::Mat instance_ids;   // CV_16U, from the ray cast; 0 = nothing
    cv::Mat raster_depth_m; // CV_32F, z from the raster pass (the RGB's own depth); 0 = nothing
    std::vector<Silhouette> silhouettes;  // one per fruit instance, in instance order
};

}  // namespace berrysynth::renderer
