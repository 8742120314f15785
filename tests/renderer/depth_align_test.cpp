#include "renderer/depth_align.h"

#include <gtest/gtest.h>

#include "renderer/ray_caster.h"
#include "renderer/renderer.h"
#include "scene/camera_presets.h"
#include "tests/renderer/test_scenes.h"

namespace berrysynth::renderer {
namespace {

std::shared_ptr<const scene::Asset> QuadAsset(double size_m, uint32_t id) {
    scene::Asset a;
    a.id = id;
    a.name = "test:quad";
    const float h = static_cast<float>(size_m / 2);
    a.mesh.positions = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
    a.mesh.triangles = {{0, 2, 1}, {0, 3, 2}};
    a.mesh.colors.assign(4, Eigen::Vector3f(0.4f, 0.35f, 0.3f));
    scene::ComputeVertexNormals(a.mesh);
    return std::make_shared<const scene::Asset>(std::move(a));
}

scene::Instance At(std::shared_ptr<const scene::Asset> asset, const Eigen::Vector3d& p, uint16_t id) {
    scene::Instance inst;
    inst.asset = std::move(asset);
    inst.world_from_object.translation() = p;
    inst.instance_id = id;
    inst.category = scene::Category::kGround;
    return inst;
}

constexpr double kBoxZ = 0.3, kWallZ = 0.6, kBoxSide = 0.06;

// The colour camera at the world origin looking along +z at a square card in front of a wall.
scene::FrameDescription CardFrame(const scene::RealSensePreset& p) {
    scene::FrameDescription frame = testing::AxisFrame();
    frame.camera = p.color;
    frame.instances.push_back(At(QuadAsset(4.0, 1), {0, 0, kWallZ}, 1));
    frame.instances.push_back(At(QuadAsset(kBoxSide, 2), {0, 0, kBoxZ}, 2));
    return frame;
}

struct Row {
    int card_first = -1, card_last = -1;  // columns of the card in the colour cast
    int holes_left = 0, holes_right = 0;  // aligned-depth holes within kBeside px of it
};
constexpr int kBeside = 100;

// The centre row: where the card is in `ids` and how many pixels of `depth` beside it are 0.
Row CentreRow(const cv::Mat& ids, const cv::Mat& depth) {
    Row r;
    const int y = ids.rows / 2;
    for (int x = 0; x < ids.cols; ++x) {
        if (ids.at<uint16_t>(y, x) != 2) continue;
        if (r.card_first < 0) r.card_first = x;
        r.card_last = x;
    }
    for (int x = std::max(0, r.card_first - kBeside); x < r.card_first; ++x) r.holes_left += depth.at<float>(y, x) == 0;
    for (int x = r.card_last + 1; x <= std::min(depth.cols - 1, r.card_last + kBeside); ++x) r.holes_right += depth.at<float>(y, x) == 0;
    return r;
}

TEST(DepthAlignTest, TheSameCameraMapsOneToOne) {
    RayCaster caster(2);
    const scene::RealSensePreset p = *scene::FindRealSensePreset("d435", 640, 480);
    scene::FrameDescription frame = CardFrame(p);
    frame.camera = p.depth;
    cv::Mat ids, depth;
    caster.Cast(frame, ids, depth);
    const cv::Mat aligned = AlignDepthToColor(depth, p.depth, p.depth, Eigen::Isometry3d::Identity());
    EXPECT_EQ(cv::norm(aligned, depth, cv::NORM_INF), 0);
}

// Ideal depth cast from the depth imager and aligned equals the colour camera's own cast, except
// for a hole beside the card on the colour imager's side (it sees wall the depth imager does
// not) as wide as the parallax f_c·|x|·(1/Z_card − 1/Z_wall).
TEST(DepthAlignTest, AlignedIdealDepthMatchesTheColourCastWithHolesOnTheColourSide) {
    RayCaster caster(2);
    for (const char* name : {"d435", "d455"}) {
        SCOPED_TRACE(name);
        const scene::RealSensePreset p = *scene::FindRealSensePreset(name, 640, 480);
        const scene::FrameDescription color_frame = CardFrame(p);
        cv::Mat color_ids, color_depth;
        caster.Cast(color_frame, color_ids, color_depth);
        scene::FrameDescription depth_frame = color_frame;
        depth_frame.camera = p.depth;
        const Eigen::Isometry3d color_from_depth = p.camera.ColorFromDepth();
        depth_frame.world_from_camera = color_frame.world_from_camera * color_from_depth;
        cv::Mat depth_ids, depth_depth;
        caster.Cast(depth_frame, depth_ids, depth_depth);
        const cv::Mat aligned = AlignDepthToColor(depth_depth, p.depth, p.color, color_from_depth);
        ASSERT_EQ(aligned.size(), color_depth.size());
        int64_t both = 0, agree = 0;
        for (int y = 0; y < aligned.rows; ++y) {
            for (int x = 0; x < aligned.cols; ++x) {
                const float a = aligned.at<float>(y, x), c = color_depth.at<float>(y, x);
                if (a == 0 || c == 0) continue;
                ++both;
                agree += std::abs(a - c) < 1e-3;
            }
        }
        // The D455's colour view is a little wider than its depth view: a border stays empty.
        EXPECT_GT(both, 0.9 * aligned.total());
        EXPECT_GT(agree, 0.998 * both) << agree << " of " << both;
        const Row r = CentreRow(color_ids, aligned);
        const double x_m = p.camera.color_in_depth_m.x();
        const double expected_px = p.color.fx * std::abs(x_m) * (1 / kBoxZ - 1 / kWallZ);
        std::printf("%s: hole beside the card %d px left, %d px right; parallax %.1f px\n", name,
                    r.holes_left, r.holes_right, expected_px);
        // D415/D435: colour left of the depth origin, hole on the left; D455: on the right.
        const int hole = x_m < 0 ? r.holes_left : r.holes_right;
        const int other = x_m < 0 ? r.holes_right : r.holes_left;
        EXPECT_NEAR(hole, expected_px, 1.5);
        EXPECT_EQ(other, 0);
    }
}

// The whole renderer: a frame with the stereo model measures from the depth imager's pose; the
// aligned image has the colour size with both shadows (stereo and colour parallax) on the left
// of the card (D435), the raw one has the depth stream's size with the card where the depth
// camera sees it.
TEST(DepthAlignTest, RendererMeasuresFromTheDepthImager) {
    Renderer renderer(2);
    const scene::RealSensePreset p = *scene::FindRealSensePreset("d435", 640, 480, 848, 480);
    scene::FrameDescription frame = CardFrame(p);
    frame.seed = 5;
    frame.stereo_depth = scene::FrameDescription::StereoDepth{p.camera, p.depth, scene::DepthAlignment::kAlignedToColor};
    const RenderedFrame aligned = renderer.Render(frame);
    ASSERT_EQ(aligned.depth_m.size(), aligned.instance_ids.size());
    const Row r = CentreRow(aligned.instance_ids, aligned.depth_m);
    // Stereo shadow in depth pixels f_d·B·(1/Zc − 1/Zw), seen by the colour camera at f_c / f_d,
    // plus the colour parallax.
    const double parallax = p.color.fx * 0.015 * (1 / kBoxZ - 1 / kWallZ);
    const double stereo = p.color.fx * p.camera.baseline_m * (1 / kBoxZ - 1 / kWallZ);
    std::printf("aligned: %d px of holes left of the card (expected about %.1f), %d right\n", r.holes_left,
                parallax + stereo, r.holes_right);
    EXPECT_NEAR(r.holes_left, parallax + stereo, 3.0);
    EXPECT_LE(r.holes_right, 1);  // an edge dropout at most

    frame.stereo_depth->alignment = scene::DepthAlignment::kDepth;
    const RenderedFrame raw = renderer.Render(frame);
    ASSERT_EQ(raw.depth_m.cols, p.depth.width);
    ASSERT_EQ(raw.depth_m.rows, p.depth.height);
    // The card's right edge at z = kBoxZ in the depth camera: x = side/2 − colour's x offset.
    const Eigen::Vector3d edge_in_depth = p.camera.DepthFromColor() * Eigen::Vector3d(kBoxSide / 2, 0, kBoxZ);
    const double edge_u = p.depth.Project(edge_in_depth)->x();
    const int y = p.depth.height / 2;
    int last_near = -1;
    for (int x = 0; x < raw.depth_m.cols; ++x) {
        const float z = raw.depth_m.at<float>(y, x);
        if (z > 0 && z < 0.45) last_near = x;
    }
    EXPECT_NEAR(last_near, edge_u, 1.5);
}

}  // namespace
}  // namespace berrysynth::renderer
