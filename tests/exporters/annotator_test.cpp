#include "exporters/annotator.h"

#include <gtest/gtest.h>

#include "renderer/renderer.h"
#include "scene/asset_library.h"
#include "scene/sampler.h"
#include "scene/spec/scene_spec.h"
#include "tests/test_paths.h"
#include "scene/orientation.h"
#include "tests/renderer/test_scenes.h"

namespace berrysynth::exporters {
namespace {

TEST(AnnotatorTest, KeypointsAndVectorFollowThePinholeFormula) {
    scene::FrameDescription frame = testing::AxisFrame(640, 480, 610);
    frame.camera.cx = 300.25;
    frame.camera.cy = 250.75;
    // A sphere "fruit" whose model axis (-Z pole to +Z pole) is turned to point right-down-away.
    scene::Instance inst;
    inst.asset = testing::SphereAsset(0.02, 24, 32, 1);
    const Eigen::Vector3d axis = Eigen::Vector3d(0.6, 0.3, 0.5).normalized();
    inst.world_from_object.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
    inst.world_from_object.translation() = Eigen::Vector3d(0.03, -0.02, 0.45);
    inst.instance_id = 5;
    frame.instances.push_back(inst);

    renderer::Renderer renderer(1);
    const renderer::RenderedFrame out = renderer.Render(frame);
    const FrameRecord record = Annotate(frame, out);
    ASSERT_EQ(record.annotations.size(), 1u);
    const AnnotationRecord& a = record.annotations[0];
    EXPECT_EQ(a.id, 1);
    EXPECT_EQ(a.instance_id, 5);
    const Eigen::Vector3d stem = inst.world_from_object.translation() - 0.02 * axis;
    const Eigen::Vector3d tip = inst.world_from_object.translation() + 0.02 * axis;
    const auto pinhole = [&](const Eigen::Vector3d& p) {
        return Eigen::Vector2d(610 * p.x() / p.z() + 300.25, 610 * p.y() / p.z() + 250.75);
    };
    EXPECT_NEAR(a.keypoints[0].u, pinhole(stem).x(), 0.5);
    EXPECT_NEAR(a.keypoints[0].v, pinhole(stem).y(), 0.5);
    EXPECT_NEAR(a.keypoints[1].u, pinhole(tip).x(), 0.5);
    EXPECT_NEAR(a.keypoints[1].v, pinhole(tip).y(), 0.5);
    EXPECT_EQ(a.keypoints[0].visibility, 2);  // the stem pole faces the camera
    EXPECT_EQ(a.keypoints[1].visibility, 1);  // the tip pole is behind the sphere
    ASSERT_TRUE(a.fruit.has_value());
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(a.fruit->stem_to_tip[i], axis[i], 1e-6);
        EXPECT_NEAR(a.fruit->cam_R_m2c[3 * i + 2], axis[i], 1e-6);  // third column
    }
    EXPECT_NEAR(a.fruit->azimuth_deg, scene::AzimuthDeg(axis), 1e-9);
    EXPECT_NEAR(a.fruit->elevation_deg, scene::ElevationDeg(axis), 1e-9);
    EXPECT_NEAR(a.fruit->cam_t_m2c[2], 450.0, 1e-6);
    EXPECT_GT(a.area, 1000);
    EXPECT_DOUBLE_EQ(a.visib_fract, 1.0);
    EXPECT_EQ(a.bbox, a.bbox_amodal);
    EXPECT_EQ(a.area_amodal, a.area);
}

TEST(AnnotatorTest, OccludedFruitHasPartialVisibility) {
    scene::FrameDescription frame = testing::AxisFrame();
    scene::Instance front, back;
    front.asset = testing::SphereAsset(0.02, 24, 32, 1);
    front.world_from_object.translation() = Eigen::Vector3d(-0.015, 0, 0.3);
    front.instance_id = 1;
    back.asset = front.asset;
    back.world_from_object.translation() = Eigen::Vector3d(0.015, 0, 0.4);
    back.instance_id = 2;
    frame.instances = {front, back};
    renderer::Renderer renderer(1);
    const renderer::RenderedFrame out = renderer.Render(frame);
    const FrameRecord record = Annotate(frame, out);
    ASSERT_EQ(record.annotations.size(), 2u);
    EXPECT_DOUBLE_EQ(record.annotations[0].visib_fract, 1.0);
    EXPECT_GT(record.annotations[1].visib_fract, 0.2);
    EXPECT_LT(record.annotations[1].visib_fract, 0.9);
    const auto& b = record.annotations[1];
    EXPECT_LT(b.bbox[2], b.bbox_amodal[2]);  // the visible box is narrower than the silhouette's
    // area_amodal counts the whole silhouette: the same sphere 4/3 as far as the front one
    // covers (3/4)^2 of its pixels; visib_fract is exactly area / area_amodal.
    const auto& a = record.annotations[0];
    EXPECT_EQ(a.area_amodal, a.area);
    EXPECT_NEAR(static_cast<double>(b.area_amodal), 0.5625 * static_cast<double>(a.area), 0.03 * a.area);
    EXPECT_LT(b.area, b.area_amodal);
    for (const AnnotationRecord& r : record.annotations) {
        EXPECT_EQ(r.visib_fract, static_cast<double>(r.area) / static_cast<double>(r.area_amodal));
    }
}

TEST(AnnotatorTest, DepthBeyondSixteenBitsIsNoDepth) {
    cv::Mat depth_m(1, 6, CV_32F);
    depth_m.at<float>(0, 0) = 0;
    depth_m.at<float>(0, 1) = 0.0002f;   // rounds to 0 units: the nearest valid depth, 1
    depth_m.at<float>(0, 2) = 1.2344f;
    depth_m.at<float>(0, 3) = 65.535f;   // the largest value that fits
    depth_m.at<float>(0, 4) = 65.5356f;  // rounds to 65536 units
    depth_m.at<float>(0, 5) = 200.0f;
    const cv::Mat units = QuantiseDepth(depth_m, kDepthUnitM);
    EXPECT_EQ(units.at<uint16_t>(0, 0), 0);
    EXPECT_EQ(units.at<uint16_t>(0, 1), 1);
    EXPECT_EQ(units.at<uint16_t>(0, 2), 1234);
    EXPECT_EQ(units.at<uint16_t>(0, 3), 65535);
    EXPECT_EQ(units.at<uint16_t>(0, 4), 0);
    EXPECT_EQ(units.at<uint16_t>(0, 5), 0);
}

// A sphere fruit whose stem point lies `inside_m` under the pole facing the camera (-Z).
std::shared_ptr<const scene::Asset> StemInside(double radius, double inside_m, uint32_t id) {
    scene::Asset a = *testing::SphereAsset(radius, 24, 32, id);
    a.axis->stem = Eigen::Vector3f(0, 0, static_cast<float>(-radius + inside_m));
    return std::make_shared<const scene::Asset>(a);
}

// DATASET.md's geometric flags: a stem point a few mm under its own surface, and under its own
// peduncle, is 2; a point whose ray meets another fruit first is 1; one outside the image is 0.
TEST(AnnotatorTest, KeypointFlagsComeFromTheFirstHitOnTheRay) {
    scene::FrameDescription frame = testing::AxisFrame();
    scene::Instance fruit, stalk, other, cut;
    fruit.asset = StemInside(0.02, 0.002, 11);
    fruit.world_from_object.translation() = Eigen::Vector3d(-0.03, 0, 0.3);
    fruit.instance_id = 1;
    // Behind `fruit`, its tip turned towards the camera: the ray to the tip meets `fruit` first.
    other.asset = testing::SphereAsset(0.02, 24, 32, 12);
    other.world_from_object.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    other.world_from_object.translation() = Eigen::Vector3d(-0.03, 0, 0.4);
    other.instance_id = 2;
    // Its stem to tip along +X, the tip beyond the image's right edge (u = 300 x / z + 160).
    cut.asset = other.asset;
    cut.world_from_object.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    cut.world_from_object.translation() = Eigen::Vector3d(0.155, 0, 0.3);
    cut.instance_id = 3;
    // A "peduncle" bead on the stem pole of `fruit`: its front 4 mm before the stem point; its
    // axis from its back (at the fruit) to its front.
    scene::Asset bead = *testing::SphereAsset(0.0015, 12, 16, 13);
    bead.axis.reset();
    bead.centreline = {{0, 0, 0.0015f}, {0, 0, -0.0015f}};
    stalk.asset = std::make_shared<const scene::Asset>(bead);
    stalk.world_from_object.translation() = Eigen::Vector3d(-0.03, 0, 0.2795);
    stalk.category = scene::Category::kPeduncle;
    stalk.fruit_instance_id = 1;
    stalk.instance_id = 4;
    frame.instances = {fruit, other, cut};
    renderer::Renderer renderer(1);
    FrameRecord record = Annotate(frame, renderer.Render(frame));
    ASSERT_EQ(record.annotations.size(), 3u);
    EXPECT_EQ(record.annotations[0].keypoints[0].visibility, 2);  // 2 mm under its own surface
    EXPECT_EQ(record.annotations[0].keypoints[1].visibility, 1);  // the far pole
    EXPECT_EQ(record.annotations[1].keypoints[1].visibility, 1);  // the tip behind `fruit`
    EXPECT_EQ(record.annotations[2].keypoints[1].visibility, 0);  // outside the image
    EXPECT_EQ(record.annotations[2].keypoints[0].visibility, 2);  // its stem pole faces left, in view

    frame.instances.push_back(stalk);
    record = Annotate(frame, renderer.Render(frame));
    EXPECT_EQ(record.annotations[0].keypoints[0].visibility, 2);  // its own peduncle hides it
    frame.instances.back().fruit_instance_id = 0;  // the same sphere, not the fruit's own part
    record = Annotate(frame, renderer.Render(frame));
    EXPECT_EQ(record.annotations[0].keypoints[0].visibility, 1);
}

// Flags never depend on the sensor: the D435 stereo model (holes, edge dropouts) gives the flags
// of ideal depth.
TEST(AnnotatorTest, KeypointFlagsIgnoreTheDepthSensor) {
    const scene::SceneSpec spec = scene::LoadSceneSpec(testing::SourceDir() / "scenes" / "realsense.yaml");
    const scene::AssetLibrary assets(spec);
    renderer::Renderer renderer(2);
    int flags = 0, visible = 0;
    for (int64_t i = 0; i < 2; ++i) {
        const scene::FrameDescription frame = scene::SampleFrame(spec, assets, i);
        ASSERT_TRUE(frame.stereo_depth.has_value());
        scene::FrameDescription ideal = frame;
        ideal.stereo_depth.reset();
        const FrameRecord sensed = Annotate(frame, renderer.Render(frame));
        const FrameRecord truth = Annotate(ideal, renderer.Render(ideal));
        ASSERT_EQ(sensed.annotations.size(), truth.annotations.size());
        for (size_t k = 0; k < truth.annotations.size(); ++k) {
            for (int j = 0; j < 2; ++j) {
                EXPECT_EQ(sensed.annotations[k].keypoints[j].visibility, truth.annotations[k].keypoints[j].visibility);
                ++flags;
                visible += truth.annotations[k].keypoints[j].visibility == 2;
            }
        }
    }
    EXPECT_GT(flags, 10);
    EXPECT_GT(visible, 0);
}

}  // namespace
}  // namespace berrysynth::exporters
