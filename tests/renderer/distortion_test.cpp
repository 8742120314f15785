#include "renderer/distortion.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "renderer/renderer.h"
#include "scene/camera_presets.h"
#include "tests/renderer/test_scenes.h"

namespace berrysynth::renderer {
namespace {

using testing::AxisFrame;
using testing::SphereAsset;

// A wide 640x480 camera with strong barrel distortion (≈155 px at the corners), so that a label
// drawn with the pinhole formula would miss by far.
scene::CameraIntrinsics Barrel() {
    scene::CameraIntrinsics k;
    k.name = "barrel";
    k.width = 640;
    k.height = 480;
    k.fx = 420;
    k.fy = 421;
    k.cx = 322.3;
    k.cy = 237.8;
    k.distortion = scene::DistortionModel::kBrownConrady;
    k.coeffs = {-0.28, 0.09, 0.0012, -0.0009, -0.012};
    return k;
}

// A D435 colour stream with made-up but realistic-size inverse Brown-Conrady coefficients.
scene::CameraIntrinsics D435ColorWithLens() {
    scene::CameraIntrinsics k =
        *scene::FindRealSenseIntrinsics("d435", scene::RealSenseStream::kColor, 640, 480);
    k.coeffs = {0.14, -0.45, 0.0015, -0.001, 0.4};
    return k;
}

scene::Instance At(std::shared_ptr<const scene::Asset> asset, const Eigen::Vector3d& p,
                   uint16_t id) {
    scene::Instance inst;
    inst.asset = std::move(asset);
    inst.world_from_object.translation() = p;
    inst.instance_id = id;
    return inst;
}

struct Blob {
    double u = 0, v = 0;
    int64_t count = 0;
};

std::map<uint16_t, Blob> Centroids(const cv::Mat& ids) {
    std::map<uint16_t, Blob> blobs;
    for (int y = 0; y < ids.rows; ++y) {
        for (int x = 0; x < ids.cols; ++x) {
            const uint16_t id = ids.at<uint16_t>(y, x);
            if (id == 0) continue;
            Blob& b = blobs[id];
            b.u += x, b.v += y, ++b.count;
        }
    }
    for (auto& [id, b] : blobs) b.u /= b.count, b.v /= b.count;
    return blobs;
}

// Small spheres whose centres project (with distortion) onto a grid of the distorted image,
// corners included.
scene::FrameDescription GridOfBerries(const scene::CameraIntrinsics& camera,
                                      std::vector<Eigen::Vector3d>* centres) {
    scene::FrameDescription frame = AxisFrame();
    frame.camera = camera;
    uint16_t id = 1;
    for (double v : {30.0, 130.0, 240.0, 350.0, 450.0}) {
        for (double u : {30.0, 175.0, 320.0, 465.0, 610.0}) {
            const Eigen::Vector3d c = 0.5 * camera.Unproject({u, v});
            centres->push_back(c);
            frame.instances.push_back(At(SphereAsset(0.008, 24, 32, id), c, id));
            ++id;
        }
    }
    return frame;
}

TEST(DistortionTest, ProjectedKeypointsLandOnTheirPixels) {
    Renderer renderer(2);
    for (const scene::CameraIntrinsics& camera : {Barrel(), D435ColorWithLens()}) {
        SCOPED_TRACE(camera.name);
        std::vector<Eigen::Vector3d> centres;
        const scene::FrameDescription frame = GridOfBerries(camera, &centres);
        const RenderedFrame out = renderer.Render(frame);
        ASSERT_EQ(out.instance_ids.cols, camera.width);
        ASSERT_EQ(out.instance_ids.rows, camera.height);
        const auto blobs = Centroids(out.instance_ids);
        double worst_px = 0, largest_shift_px = 0;
        for (size_t i = 0; i < centres.size(); ++i) {
            const uint16_t id = static_cast<uint16_t>(i + 1);
            ASSERT_TRUE(blobs.count(id)) << "sphere " << id << " is missing";
            const Eigen::Vector2d uv = *camera.Project(centres[i]);
            const Blob& b = blobs.at(id);
            const double error = std::hypot(b.u - uv.x(), b.v - uv.y());
            EXPECT_LT(error, 0.5) << "sphere " << id << " at (" << uv.x() << ", " << uv.y()
                                  << "): centroid (" << b.u << ", " << b.v << ")";
            worst_px = std::max(worst_px, error);
            const Eigen::Vector2d pinhole =
                camera.PinholeProject(centres[i].head<2>() / centres[i].z());
            largest_shift_px = std::max(largest_shift_px, (pinhole - uv).norm());
        }
        std::printf(
            "%s: keypoint vs mask centroid, worst %.3f px (lens moves points up to %.1f px)\n",
            camera.name.c_str(), worst_px, largest_shift_px);
        // Without distortion handling the labels would be off by this much: the test can tell.
        EXPECT_GT(largest_shift_px, 3.0);
    }
}

TEST(DistortionTest, IdsAndDepthAreNeverInterpolated) {
    Renderer renderer(2);
    const scene::CameraIntrinsics camera = Barrel();
    const DistortionResampler lens(camera);
    std::vector<Eigen::Vector3d> centres;
    scene::FrameDescription frame = GridOfBerries(camera, &centres);
    // Overlapping spheres: ids 1 and 2 meet with different depths.
    frame.instances.push_back(At(SphereAsset(0.05, 32, 48, 90), {0.01, 0.0, 0.45}, 90));
    frame.instances.push_back(At(SphereAsset(0.05, 32, 48, 91), {0.06, 0.02, 0.55}, 91));
    frame.camera = lens.pinhole();
    const RenderedFrame pinhole = renderer.Render(frame);
    const RenderedFrame out = lens.Apply(pinhole);
    std::set<uint16_t> ids_in;
    for (auto it = pinhole.instance_ids.begin<uint16_t>();
         it != pinhole.instance_ids.end<uint16_t>(); ++it)
        ids_in.insert(*it);
    for (int v = 0; v < camera.height; ++v) {
        for (int u = 0; u < camera.width; ++u) {
            const cv::Point2f p = lens.PinholePosition(u, v);
            // One pixel of margin for the bilinear neighbour.
            ASSERT_GE(p.x, 1.0f - 1e-3f);
            ASSERT_GE(p.y, 1.0f - 1e-3f);
            ASSERT_LE(p.x, lens.pinhole().width - 2 + 1e-3f);
            ASSERT_LE(p.y, lens.pinhole().height - 2 + 1e-3f);
            const int x = static_cast<int>(std::floor(p.x + 0.5f)),
                      y = static_cast<int>(std::floor(p.y + 0.5f));
            ASSERT_EQ(out.instance_ids.at<uint16_t>(v, u), pinhole.instance_ids.at<uint16_t>(y, x));
            ASSERT_EQ(out.depth_m.at<float>(v, u), pinhole.depth_m.at<float>(y, x));
            ASSERT_TRUE(ids_in.count(out.instance_ids.at<uint16_t>(v, u)));
        }
    }
    // The depth of a ray through a sphere's centre is the distance to its front along that ray.
    int checked = 0;
    for (size_t i = 0; i < centres.size(); ++i) {
        const Eigen::Vector2d uv = *camera.Project(centres[i]);
        const int u = static_cast<int>(std::lround(uv.x())),
                  v = static_cast<int>(std::lround(uv.y()));
        if (out.instance_ids.at<uint16_t>(v, u) != i + 1) continue;  // behind the big ones
        ++checked;
        const Eigen::Vector3d ray = camera.Unproject({double(u), double(v)});
        // |t·ray - c| = r on the near side.
        const double a = ray.squaredNorm(), b = -2 * ray.dot(centres[i]);
        const double c = centres[i].squaredNorm() - 0.008 * 0.008;
        const double t = (-b - std::sqrt(b * b - 4 * a * c)) / (2 * a);
        EXPECT_NEAR(out.depth_m.at<float>(v, u), t, 5e-4) << "sphere " << i + 1;
    }
    EXPECT_GE(checked, 23);
}

TEST(DistortionTest, ZeroCoefficientsChangeNothing) {
    Renderer renderer(2);
    scene::CameraIntrinsics camera =
        *scene::FindRealSenseIntrinsics("d435", scene::RealSenseStream::kColor, 640, 480);
    EXPECT_FALSE(camera.HasDistortion());
    const scene::CameraIntrinsics covering = CoveringPinhole(camera);
    EXPECT_EQ(covering.width, camera.width);
    EXPECT_EQ(covering.height, camera.height);
    EXPECT_EQ(covering.cx, camera.cx);
    EXPECT_EQ(covering.distortion, scene::DistortionModel::kNone);
    std::vector<Eigen::Vector3d> centres;
    const scene::FrameDescription frame = GridOfBerries(camera, &centres);
    const RenderedFrame a = renderer.Render(frame);
    const RenderedFrame b = DistortionResampler(camera).Apply(renderer.Render(frame));
    EXPECT_EQ(cv::norm(a.color_bgr, b.color_bgr, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(a.instance_ids, b.instance_ids, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(a.depth_m, b.depth_m, cv::NORM_INF), 0);
    EXPECT_EQ(a.silhouettes.size(), centres.size());
}

TEST(DistortionTest, SilhouettesMatchTheDistortedIdMap) {
    Renderer renderer(2);
    const scene::CameraIntrinsics camera = Barrel();
    std::vector<Eigen::Vector3d> centres;
    scene::FrameDescription frame = GridOfBerries(camera, &centres);
    // Sphere 13 (the centre one) is half hidden behind a larger one in front of it.
    frame.instances.push_back(
        At(SphereAsset(0.01, 24, 32, 99), centres[12] * 0.8 + Eigen::Vector3d(0.008, 0, 0), 99));
    frame.instances.back().category = scene::Category::kGround;
    const RenderedFrame out = renderer.Render(frame);
    ASSERT_EQ(out.silhouettes.size(), centres.size());
    const auto blobs = Centroids(out.instance_ids);
    for (const Silhouette& s : out.silhouettes) {
        SCOPED_TRACE("sphere " + std::to_string(s.instance_id));
        ASSERT_TRUE(blobs.count(s.instance_id));
        int64_t visible = 0;
        cv::Rect box;
        for (int y = 0; y < out.instance_ids.rows; ++y) {
            for (int x = 0; x < out.instance_ids.cols; ++x) {
                if (out.instance_ids.at<uint16_t>(y, x) != s.instance_id) continue;
                ++visible;
                box |= cv::Rect(x, y, 1, 1);
            }
        }
        if (s.instance_id == 13) {
            EXPECT_LT(visible, s.pixel_count * 0.8);
            EXPECT_EQ(box & s.bbox, box);  // the visible part lies inside the silhouette's box
        } else {
            EXPECT_EQ(visible, s.pixel_count);
            EXPECT_EQ(box, s.bbox);
        }
    }
}

// Writes the distorted render next to the pinhole one with each keypoint marked, when
// BERRYSYNTH_CAMERA_PICS names a folder.
TEST(DistortionTest, Pictures) {
    const char* dir = std::getenv("BERRYSYNTH_CAMERA_PICS");
    if (dir == nullptr) GTEST_SKIP() << "set BERRYSYNTH_CAMERA_PICS to a folder to get pictures";
    Renderer renderer(2);
    const scene::CameraIntrinsics camera = Barrel();
    std::vector<Eigen::Vector3d> centres;
    scene::FrameDescription frame = GridOfBerries(camera, &centres);
    for (auto& inst : frame.instances) {
        inst.asset = SphereAsset(0.02, 24, 32, inst.instance_id);
    }
    const RenderedFrame distorted = renderer.Render(frame);
    scene::FrameDescription pinhole_frame = frame;
    pinhole_frame.camera.distortion = scene::DistortionModel::kNone;
    const RenderedFrame pinhole = renderer.Render(pinhole_frame);
    cv::Mat side(camera.height, 2 * camera.width, CV_8UC3);
    pinhole.color_bgr.copyTo(side(cv::Rect(0, 0, camera.width, camera.height)));
    distorted.color_bgr.copyTo(side(cv::Rect(camera.width, 0, camera.width, camera.height)));
    for (const Eigen::Vector3d& c : centres) {
        const Eigen::Vector2d uv = *camera.Project(c);
        const Eigen::Vector2d pin = camera.PinholeProject(c.head<2>() / c.z());
        // A cross at (u, v) of the panel starting at column x0, clipped to that panel.
        const auto cross = [&](const Eigen::Vector2d& p, int x0) {
            const int u = static_cast<int>(std::lround(p.x())),
                      v = static_cast<int>(std::lround(p.y()));
            for (int d = -4; d <= 4; ++d) {
                for (const auto& [x, y] : {std::pair{u + d, v}, std::pair{u, v + d}}) {
                    if (x >= 0 && y >= 0 && x < camera.width && y < camera.height) {
                        side.at<cv::Vec3b>(y, x0 + x) = {255, 255, 0};
                    }
                }
            }
        };
        cross(pin, 0);
        cross(uv, camera.width);
    }
    std::filesystem::create_directories(dir);
    testing::WritePpm(std::filesystem::path(dir) / "distortion_pinhole_vs_barrel.ppm", side);
}

}  // namespace
}  // namespace berrysynth::renderer
