// Translucent fruit (scene::MaterialOverride::translucency): a berry lit from behind glows red
// where its flesh is thin, at its outline, and stays dark where it is thick; lit from the front
// it shades almost as the opaque berry; its own flesh attenuates the light and anything else
// stops it; opaque instances beside it render as before, byte for byte.
#include <gtest/gtest.h>

#include <cmath>

#include "renderer/renderer.h"
#include "tests/renderer/test_scenes.h"

namespace berrysynth::renderer {
namespace {

using testing::AxisFrame;
using testing::SphereAsset;
using testing::SquareAsset;

constexpr double kRadiusM = 0.015, kDistanceM = 0.3, kFocalPx = 600;
constexpr double kRadiusPx = kFocalPx * kRadiusM / kDistanceM;  // 30 px, about the outline

scene::Instance Berry(const Eigen::Vector3d& p, uint16_t id, float translucency) {
    scene::Instance inst;
    inst.asset = SphereAsset(kRadiusM, 24, 48, id);  // red: linear (0.6, 0.05, 0.05)
    // Its poles up and down, and turned a little: rays along the optical axis would run down
    // the meridian edges that meet at a pole facing the camera, and slip between them.
    inst.world_from_object.linear() = (Eigen::AngleAxisd(1.3, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ())).toRotationMatrix();
    inst.world_from_object.translation() = p;
    inst.instance_id = id;
    inst.category = scene::Category::kFruit;
    inst.material.translucency = translucency;
    return inst;
}

// A red ball on the optical axis on a black sky, dim ambient light, one light travelling along
// `direction` (world = camera frame: +z away from the camera).
scene::FrameDescription BerryFrame(const Eigen::Vector3d& direction, float translucency) {
    scene::FrameDescription frame = AxisFrame(161, 121, kFocalPx);
    frame.background = {0, 0, 0};
    frame.ambient_sky = frame.ambient_ground = {0.05f, 0.05f, 0.05f};
    frame.lights[0].direction_world = direction.normalized();
    frame.lights[0].radiance = {3, 3, 3};
    frame.instances.push_back(Berry({0, 0, kDistanceM}, 1, translucency));
    return frame;
}

// The mean BGR of the ball's pixels whose distance from the image centre, in ball radii, lies in
// [from, to).
cv::Scalar Ring(const RenderedFrame& r, double from, double to) {
    cv::Mat ring(r.color_bgr.size(), CV_8U, cv::Scalar(0));
    for (int y = 0; y < ring.rows; ++y) {
        for (int x = 0; x < ring.cols; ++x) {
            const double d = std::hypot(x - 80, y - 60) / kRadiusPx;
            ring.at<uint8_t>(y, x) = d >= from && d < to && r.instance_ids.at<uint16_t>(y, x) == 1 ? 255 : 0;
        }
    }
    EXPECT_GT(cv::countNonZero(ring), 20) << from << "-" << to;
    return cv::mean(r.color_bgr, ring);
}

const Eigen::Vector3d kFromBehind(0.0, -0.15, -1.0);  // towards the camera, a little upwards
const Eigen::Vector3d kFromFront(0.2, 0.1, 1.0);       // from behind the camera

TEST(TranslucencyTest, ABacklitBerryGlowsRedAtItsOutlineAndStaysDarkInside) {
    Renderer renderer(2);
    const RenderedFrame opaque = renderer.Render(BerryFrame(kFromBehind, 0));
    const RenderedFrame translucent = renderer.Render(BerryFrame(kFromBehind, 1));
    EXPECT_EQ(cv::norm(opaque.instance_ids != translucent.instance_ids, cv::NORM_L1), 0);
    const cv::Scalar rim_opaque = Ring(opaque, 0.85, 1.1), rim = Ring(translucent, 0.85, 1.1);
    EXPECT_GT(rim[2], rim_opaque[2] + 40) << "the outline's red, opaque " << rim_opaque[2];
    EXPECT_GT(rim[2], 2.5 * rim[1]) << "red over green at the outline";
    EXPECT_GT(rim[2], 2.5 * rim[0]) << "red over blue at the outline";
    // The middle: light crosses over 2.6 cm of flesh there, exp(-26 / 5) = 0.6 % of it passes.
    const cv::Scalar middle_opaque = Ring(opaque, 0, 0.5), middle = Ring(translucent, 0, 0.5);
    EXPECT_LT(middle[2] - middle_opaque[2], 15) << "the middle's red, opaque " << middle_opaque[2];
    EXPECT_GT(rim[2], middle[2] + 40) << "the outline's red against the middle's";
}

TEST(TranslucencyTest, AFrontLitBerryShadesAlmostAsTheOpaqueOne) {
    Renderer renderer(2);
    const RenderedFrame opaque = renderer.Render(BerryFrame(kFromFront, 0));
    const RenderedFrame translucent = renderer.Render(BerryFrame(kFromFront, 1));
    const cv::Mat berry = opaque.instance_ids == 1;
    cv::Mat difference;
    cv::absdiff(opaque.color_bgr, translucent.color_bgr, difference);
    EXPECT_LT(cv::mean(difference, berry)[2], 3) << "mean |red difference| over the berry";
    const cv::Vec3b a = opaque.color_bgr.at<cv::Vec3b>(60, 80), b = translucent.color_bgr.at<cv::Vec3b>(60, 80);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(a[c], b[c]) << "the middle, facing the light: channel " << c;
    // The terminator is softened: some pixels there gain light, none loses much.
    double most_lost = 0;
    for (int y = 0; y < berry.rows; ++y) {
        for (int x = 0; x < berry.cols; ++x) {
            if (berry.at<uint8_t>(y, x)) most_lost = std::max(most_lost, double(opaque.color_bgr.at<cv::Vec3b>(y, x)[2]) - translucent.color_bgr.at<cv::Vec3b>(y, x)[2]);
        }
    }
    EXPECT_LE(most_lost, 1);
    EXPECT_GT(cv::norm(opaque.color_bgr, translucent.color_bgr, cv::NORM_INF), 0);
}

// A leaf-sized square between the berry and the light behind it: the berry's own flesh passes
// light, another caster does not.
TEST(TranslucencyTest, AnotherCasterStopsTheTransmittedLight) {
    Renderer renderer(2);
    scene::FrameDescription frame = BerryFrame(kFromBehind, 1);
    scene::Instance leaf;
    leaf.asset = SquareAsset(0.04, 7, 0.3f);
    leaf.world_from_object.translation() = Eigen::Vector3d(0, 0, kDistanceM + 0.03);
    leaf.instance_id = 7;
    leaf.category = scene::Category::kOther;
    frame.instances.push_back(leaf);
    const RenderedFrame shaded = renderer.Render(frame);
    frame.instances[0].material.translucency = 0;
    const RenderedFrame opaque = renderer.Render(frame);
    const cv::Scalar rim = Ring(shaded, 0.85, 1.1), rim_opaque = Ring(opaque, 0.85, 1.1);
    EXPECT_NEAR(rim[2], rim_opaque[2], 2) << "the outline's red in the leaf's shadow";
}

// An opaque berry beside a translucent one renders exactly as beside an opaque one: the
// translucency's mask and the opaque shading leave opaque pixels alone.
TEST(TranslucencyTest, OpaqueInstancesBesideATranslucentOneKeepTheirBytes) {
    Renderer renderer(2);
    for (const Eigen::Vector3d& direction : {kFromBehind, kFromFront}) {
        scene::FrameDescription frame = BerryFrame(direction, 0);
        frame.instances[0].world_from_object.translation().x() = -0.02;
        frame.instances.push_back(Berry({0.02, 0, kDistanceM}, 2, 0));
        frame.quality.occlusion_rays = 4;
        const RenderedFrame both_opaque = renderer.Render(frame);
        frame.instances[0].material.translucency = 0.8f;
        const RenderedFrame one_translucent = renderer.Render(frame);
        const cv::Mat second = both_opaque.instance_ids == 2;
        ASSERT_GT(cv::countNonZero(second), 1000);
        cv::Mat difference;
        cv::absdiff(both_opaque.color_bgr, one_translucent.color_bgr, difference);
        cv::Mat changed;
        cv::reduce(difference.reshape(1, difference.rows * difference.cols), changed, 1, cv::REDUCE_MAX);
        changed = changed.reshape(1, difference.rows);
        EXPECT_EQ(cv::countNonZero(changed & second), 0) << "opaque pixels changed";
        EXPECT_GT(cv::countNonZero(changed & (both_opaque.instance_ids == 1)), 0) << "the translucent berry changed";
    }
}

}  // namespace
}  // namespace berrysynth::renderer
