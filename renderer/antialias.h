// Anti-aliasing of the colour image (render.antialias = n above 1) by supersampled coverage:
// the pixels on a silhouette or a depth step (EdgePixels) get n x n rays each
// (RayCaster::CastSubpixels), and each ray takes the colour shaded at the nearest pixel centre
// of the 3x3 around it that sees the same surface; the pixel's colour is their mean in linear
// light. A camera's pixel integrates the light of what covers it, and so does this at the
// edges, which are where the one-ray image differs from it; shading (shadow edges, textures)
// stays sampled at pixel centres, as with multisampling. The labels stay the centre ray's.
#pragma once

#include <opencv2/core.hpp>
#include <cstdint>
#include <vector>

namespace berrysynth::renderer {

// What one subpixel ray sees: the instance id (0: nothing) and its z-depth in metres.
struct SubpixelHit {
    uint16_t instance_id = 0;
    float depth_m = 0;
};

// The pixels whose right or lower neighbour sees another instance, or a surface more than 2 %
// nearer or farther, both pixels of each such pair, by 4x4 tiles (row by row in each). A
// straight edge that crosses a pixel's square passes between its centre and a 4-neighbour's, so
// these are all the pixels that an edge crosses.
std::vector<cv::Point> EdgePixels(const cv::Mat& instance_ids, const cv::Mat& depth_m);

// Where subpixel ray k of n x n (row by row) of pixel (x, y) passes, in pixel coordinates (pixel
// (x, y)'s centre is at (x, y)): the centres of an n x n grid over the pixel's square.
cv::Point2f SubpixelPosition(const cv::Point& pixel, int k, int n);

// Replaces the colour of each of `pixels` with the mean, in linear light, of its n x n subpixel
// rays' colours (`hits`, n x n per pixel in order): the colour of the nearest pixel centre in
// the 3x3 around it whose ray saw the same instance and whose colour was shaded within 5 % of
// the ray's depth (raster_depth_m; where the ray sees nothing, a pixel where both saw nothing),
// the pixel's own where none did (a surface narrower than a pixel that no centre sees). `color`
// is CV_8UC3 sRGB or CV_32FC3 linear, raster_depth_m its depth (Rasterizer::Shade's).
void ResolveCoverage(cv::Mat& color, const cv::Mat& raster_depth_m, const cv::Mat& instance_ids, const std::vector<cv::Point>& pixels,
                     int n, const std::vector<SubpixelHit>& hits);

}  // namespace berrysynth::renderer
