#include "scene/frame.h"

#include <algorithm>

#include "scene/error.h"

namespace berrysynth::scene {

const char* CategoryName(Category c) {
    switch (c) {
        case Category::kFruit: return "strawberry";
        case Category::kPlant: return "plant";
        case Category::kPeduncle: return "peduncle";
        case Category::kFlower: return "flower";
        case Category::kGround: return "ground";
        case Category::kOther: return "other";
    }
    CheckFailed("a known category", __FILE__, __LINE__);
}

const char* CategorySupercategory(Category c) {
    switch (c) {
        case Category::kFruit:
        case Category::kPeduncle: return "fruit";
        case Category::kPlant:
        case Category::kFlower: return "foliage";
        case Category::kGround:
        case Category::kOther: return "scene";
    }
    CheckFailed("a known category", __FILE__, __LINE__);
}

std::span<const char* const> KeypointNames(Category c) {
    static constexpr const char* kFruit[] = {"stem", "tip"};
    static constexpr const char* kPeduncle[] = {"calyx", "picking_point", "end"};
    if (c == Category::kFruit) return kFruit;
    if (c == Category::kPeduncle) return kPeduncle;
    return {};
}

std::vector<Eigen::Vector3f> ModelKeypoints(const Instance& inst) {
    const Asset& a = *inst.asset;
    if (inst.category == Category::kFruit) {
        if (!a.axis) return {};  // a mesh drawn as fruit without one (renderer tests)
        return {a.axis->stem, a.axis->tip};
    }
    if (inst.category != Category::kPeduncle) return {};
    const std::vector<Eigen::Vector3f>& c = a.centreline;
    BERRYSYNTH_CHECK(c.size() >= 2);
    // The picking point: picking_offset_m along the polyline (the loader keeps it on the stalk).
    Eigen::Vector3f picking = c.back();
    double left = inst.picking_offset_m;
    for (size_t i = 1; i < c.size(); ++i) {
        const double step = (c[i] - c[i - 1]).norm();
        if (left <= step) {
            picking = c[i - 1] + static_cast<float>(step > 0 ? left / step : 0.0) * (c[i] - c[i - 1]);
            break;
        }
        left -= step;
    }
    return {c.front(), picking, c.back()};
}

bool AnyTranslucent(const FrameDescription& frame) {
    return std::any_of(frame.instances.begin(), frame.instances.end(),
                       [](const Instance& inst) { return inst.material.translucency > 0; });
}

}  // namespace berrysynth::scene
