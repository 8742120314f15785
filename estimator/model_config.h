// What defines one orientation estimator: the input it expects and the network's shape. Stored in
// the model file, so that eval and predict build exactly the crops the network was trained on.
#pragma once

#include <string>

namespace berrysynth::estimator {

enum class Modality { kRgb, kRgbd };
std::string ModalityName(Modality modality);  // "rgb", "rgbd"
// Throws Error (bad input) for anything but "rgb" or "rgbd".
Modality ParseModality(const std::string& name);
inline int ChannelCount(Modality modality) { return modality == Modality::kRgbd ? 4 : 3; }

// How a berry's crop is cut from the frame (crop.h has the geometry).
struct CropConfig {
    int input_size_px = 64;  // the square crop's side after resizing
    // Context added around the box on each side, as a fraction of the box's longer side: the crop
    // is a square of side max(w, h) * (1 + 2 * margin) centred on the box.
    double margin = 0.15;
    // The depth channel is (depth - reference) / depth_scale_m, clamped to +-depth_clamp; the
    // reference is a median depth of the fruit (crop.h), invalid pixels are 0.
    double depth_scale_m = 0.03;
    double depth_clamp = 3.0;
};

struct ModelConfig {
    Modality modality = Modality::kRgbd;
    CropConfig crop;
    // VGG16's channel counts {64, 128, 256, 512, 512} and its 4096-wide FC layers times `width`.
    double width = 0.125;
    bool batch_norm = true;
    double dropout = 0.0;  // before each hidden FC layer; 0 turns it off
    // The network learns the orientation in the frame of the ray through the crop centre (z along
    // the ray) and predictions are rotated back into the camera frame. A berry looks the same
    // wherever it sits in the image only in that frame: at the border of a 69-degree lens the ray
    // is 35 degrees off the optical axis, and a camera-frame label would be that much off.
    bool ray_frame = true;
    // Left-right mirror symmetry: training mirrors each crop at random (its label's x negated in
    // the network's frame), and predictions are the mean of the outputs for the crop and its
    // mirror (x negated back). A berry and its mirror image are both berries, so this doubles
    // the looks a set holds, and the mirrored crop's prediction is exactly the mirrored
    // prediction. Negating x is the crop's mirror exactly on the optical axis; off it the ray
    // frame's x turns away from the image's u, by up to 4.9 degrees at the corners of a 640x480
    // image at fx 616 and 10.4 at fx 383 (computed from RayFromCamera's rotation), so a corner
    // crop's mirrored label is off by up to twice that.
    bool mirror = false;
};

}  // namespace berrysynth::estimator
