#include "renderer/renderer.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <fstream>

#include "scene/error.h"
#include "scene/procedural/foliage.h"
#include "scene/rng.h"
#include "scene/sampler.h"
#include "tests/test_paths.h"
#include "tests/renderer/test_scenes.h"

namespace berrysynth::renderer {
namespace {

using testing::AxisFrame;
using testing::SphereAsset;
using testing::SquareAsset;

scene::Instance At(std::shared_ptr<const scene::Asset> asset, const Eigen::Vector3d& p, uint16_t id,
                   const Eigen::Matrix3d& r = Eigen::Matrix3d::Identity()) {
    scene::Instance inst;
    inst.asset = std::move(asset);
    inst.world_from_object.linear() = r;
    inst.world_from_object.translation() = p;
    inst.instance_id = id;
    return inst;
}

// Pixels where both passes cover, where they agree on depth, and where coverage agrees.
struct Agreement {
    double depth_fraction = 0, coverage_fraction = 0;
    int64_t both = 0;
};

Agreement Compare(const RenderedFrame& f) {
    Agreement a;
    int64_t depth_ok = 0, coverage_ok = 0;
    for (int y = 0; y < f.depth_m.rows; ++y) {
        for (int x = 0; x < f.depth_m.cols; ++x) {
            const float raster = f.raster_depth_m.at<float>(y, x), ray = f.depth_m.at<float>(y, x);
            coverage_ok += (raster > 0) == (f.instance_ids.at<uint16_t>(y, x) > 0);
            if (raster > 0 && ray > 0) {
                ++a.both;
                depth_ok += std::abs(raster - ray) <= 0.001f;
            }
        }
    }
    a.depth_fraction = a.both ? static_cast<double>(depth_ok) / a.both : 0;
    a.coverage_fraction = static_cast<double>(coverage_ok) / f.depth_m.total();
    return a;
}

TEST(RendererTest, SphereOnAxisGivesDepthDMinusRAtTheCentrePixel) {
    Renderer renderer(2);
    for (const double d : {0.3, 0.55, 1.2}) {
        const double r = 0.02;
        scene::FrameDescription frame = AxisFrame();
        frame.instances.push_back(At(SphereAsset(r, 64, 96, 1), {0, 0, d}, 7));
        const RenderedFrame out = renderer.Render(frame);
        const int cx = 160, cy = 120;
        EXPECT_NEAR(out.depth_m.at<float>(cy, cx), d - r, 1e-4) << "ray-cast depth at d = " << d;
        EXPECT_NEAR(out.raster_depth_m.at<float>(cy, cx), d - r, 1e-4) << "raster depth at d = " << d;
        EXPECT_EQ(out.instance_ids.at<uint16_t>(cy, cx), 7);
        EXPECT_EQ(out.instance_ids.at<uint16_t>(0, 0), 0);
        EXPECT_EQ(out.depth_m.at<float>(0, 0), 0.0f);
        // The silhouette's radius in pixels is f r / sqrt(d^2 - r^2).
        const double radius_px = 300 * r / std::sqrt(d * d - r * r);
        const int64_t expected = static_cast<int64_t>(std::numbers::pi * radius_px * radius_px);
        ASSERT_EQ(out.silhouettes.size(), 1u);
        EXPECT_NEAR(out.silhouettes[0].pixel_count, expected, 0.05 * expected + 8);
    }
}

TEST(RendererTest, RasterAndRayCastAgree) {
    Renderer renderer(2);
    scene::FrameDescription frame = AxisFrame(640, 480, 600);
    frame.camera.cx = 319.5;
    frame.camera.cy = 239.5;
    scene::Rng rng(3);
    uint16_t id = 1;
    for (int i = 0; i < 25; ++i) {
        const Eigen::Vector3d p(rng.Uniform(-0.15, 0.15), rng.Uniform(-0.1, 0.1), rng.Uniform(0.35, 0.7));
        const Eigen::Matrix3d r = Eigen::AngleAxisd(rng.Uniform(0, 6.3), Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized()).toRotationMatrix();
        frame.instances.push_back(At(SphereAsset(rng.Uniform(0.01, 0.03), 12, 16, id), p, id, r));
        ++id;
    }
    const RenderedFrame out = renderer.Render(frame);
    const Agreement a = Compare(out);
    EXPECT_GT(a.both, 20000);
    EXPECT_GE(a.depth_fraction, 0.999);
    EXPECT_GE(a.coverage_fraction, 0.999);
}

// A written frame handed back as `reuse` is filled again in place (no large image allocated per
// frame in a run), and the frame is the same as one rendered into fresh buffers.
TEST(RendererTest, ReusedBuffersAreFilledInPlaceWithTheSameFrame) {
    Renderer renderer(2);
    scene::FrameDescription frame = AxisFrame(160, 120, 150);
    frame.instances.push_back(At(SphereAsset(0.05, 12, 16, 1), Eigen::Vector3d(0.01, 0, 0.5), 1, Eigen::Matrix3d::Identity()));
    const RenderedFrame fresh = renderer.Render(frame);
    RenderedFrame spare = renderer.Render(AxisFrame(160, 120, 150));  // an earlier frame: nothing in view
    const std::vector<const uchar*> memory = {spare.color_bgr.data, spare.depth_m.data, spare.instance_ids.data, spare.raster_depth_m.data};
    const RenderedFrame reused = renderer.Render(frame, std::move(spare));
    EXPECT_EQ((std::vector<const uchar*>{reused.color_bgr.data, reused.depth_m.data, reused.instance_ids.data, reused.raster_depth_m.data}), memory);
    for (const auto& [a, b] : {std::pair(&fresh.color_bgr, &reused.color_bgr), std::pair(&fresh.depth_m, &reused.depth_m),
                               std::pair(&fresh.instance_ids, &reused.instance_ids), std::pair(&fresh.raster_depth_m, &reused.raster_depth_m)}) {
        EXPECT_EQ(cv::norm(*a, *b, cv::NORM_INF), 0.0);
    }
    EXPECT_GT(cv::countNonZero(reused.instance_ids), 500);
    ASSERT_EQ(reused.silhouettes.size(), 1u);
    EXPECT_EQ(reused.silhouettes[0].pixel_count, fresh.silhouettes[0].pixel_count);
}

// Prepare fills both the raster's and the ray cast's cache: a frame then draws the prepared mesh,
// exactly as a frame that built it lazily. Both caches are keyed by asset id, so an asset that
// only shares the prepared one's id shows which mesh each pass drew (a Prepare that did nothing
// would draw the smaller sphere).
TEST(RendererTest, PreparedAssetsAreWhatFramesDraw) {
    const auto frame_of = [](std::shared_ptr<const scene::Asset> asset) {
        scene::FrameDescription frame = AxisFrame(160, 120, 150);
        frame.instances.push_back(At(std::move(asset), Eigen::Vector3d(0.01, 0, 0.5), 1, Eigen::Matrix3d::Identity()));
        return frame;
    };
    const std::shared_ptr<const scene::Asset> big = SphereAsset(0.05, 24, 32, 1), small = SphereAsset(0.02, 24, 32, 1);
    Renderer lazy(2), other(2), prepared(2);
    const RenderedFrame a = lazy.Render(frame_of(big));
    ASSERT_LT(cv::countNonZero(other.Render(frame_of(small)).instance_ids), cv::countNonZero(a.instance_ids) / 2);
    prepared.Prepare({big});
    const RenderedFrame b = prepared.Render(frame_of(small));
    for (const auto& [x, y] : {std::pair(&a.color_bgr, &b.color_bgr), std::pair(&a.depth_m, &b.depth_m),
                               std::pair(&a.instance_ids, &b.instance_ids), std::pair(&a.raster_depth_m, &b.raster_depth_m)}) {
        EXPECT_EQ(cv::norm(*x, *y, cv::NORM_INF), 0.0);
    }
    EXPECT_GT(cv::countNonZero(b.instance_ids), 500);
}

// The mask of one card leaf seen from above covers 45-80 % of what its cards cover when made
// opaque (textures removed), as the outlines fill their tiles (PlantTest in tests/scene): the
// instance map holds leaflets, not cards. The two passes agree on it.
TEST(RendererTest, AlphaCardLeafMaskIsItsOutline) {
    scene::PlantParams p = scene::DefaultPlant();
    p.leaf_count = 1;
    p.leaves = scene::LeafForm::kCards;
    scene::Asset leaf;
    leaf.id = scene::NextAssetId();
    leaf.mesh = scene::GeneratePlant(p).leaves;
    scene::Asset opaque_leaf = leaf;
    opaque_leaf.id = scene::NextAssetId();
    opaque_leaf.mesh.texture = nullptr;
    Renderer renderer(2);
    int pixels[2] = {0, 0};
    for (int opaque = 0; opaque < 2; ++opaque) {
        scene::FrameDescription frame = AxisFrame(640, 480, 600);
        const scene::Bounds b = scene::ComputeBounds(leaf.mesh);
        const Eigen::Vector3d centre = b.Centre().cast<double>();
        frame.world_from_camera = scene::LookAt(centre + Eigen::Vector3d(0, 0, 0.4), centre, Eigen::Vector3d::UnitX());
        scene::Instance inst = At(std::make_shared<const scene::Asset>(opaque ? opaque_leaf : leaf), Eigen::Vector3d::Zero(), 5);
        inst.category = scene::Category::kPlant;
        frame.instances.push_back(inst);
        const RenderedFrame out = renderer.Render(frame);
        pixels[opaque] = cv::countNonZero(out.instance_ids == 5);
        const Agreement a = Compare(out);
        EXPECT_GE(a.depth_fraction, 0.999);
        EXPECT_GE(a.coverage_fraction, 0.999);
    }
    const double ratio = static_cast<double>(pixels[0]) / pixels[1];
    std::printf("one card leaf from above: %d pixels with alpha, %d opaque: %.3f\n", pixels[0], pixels[1], ratio);
    EXPECT_GT(pixels[1], 10000);
    EXPECT_GT(ratio, 0.45);
    EXPECT_LT(ratio, 0.8);
}

// scenes/foliage_cards.yaml: berries hanging among plants whose leaflets are alpha-textured
// cards. The two passes agree as on plain geometry (coverage included: the raster discards the
// texels the ray cast's filter skips), and the leaf masks follow the leaflet outlines: with the
// same cards made opaque (textures removed) the leaves cover at least 1.15 times the pixels
// (leaves overlap a lot here; AlphaCardLeafMaskIsItsOutline measures one leaf).
TEST(RendererTest, RasterAndRayCastAgreeAmongAlphaCardLeaves) {
    const scene::SceneSpec spec = scene::LoadSceneSpec(testing::SourceDir() / "scenes" / "foliage_cards.yaml");
    const scene::AssetLibrary assets(spec);
    Renderer renderer(2);
    for (int64_t i = 0; i < 2; ++i) {
        const scene::FrameDescription frame = scene::SampleFrame(spec, assets, i);
        const RenderedFrame out = renderer.Render(frame);
        const Agreement a = Compare(out);
        EXPECT_GT(a.both, 50000) << "frame " << i;
        EXPECT_GE(a.depth_fraction, 0.999) << "frame " << i;
        EXPECT_GE(a.coverage_fraction, 0.999) << "frame " << i;

        scene::FrameDescription opaque = frame;
        const auto pixels = [](const RenderedFrame& r, const scene::FrameDescription& f, scene::Category category) {
            cv::Mat mask = cv::Mat::zeros(r.instance_ids.size(), CV_8U);
            for (const scene::Instance& inst : f.instances) {
                if (inst.category == category) mask |= r.instance_ids == inst.instance_id;
            }
            return cv::countNonZero(mask);
        };
        int cards = 0;
        for (scene::Instance& inst : opaque.instances) {
            if (inst.category != scene::Category::kPlant || !inst.asset->mesh.texture) continue;  // the ground has its tile
            ++cards;
            scene::Asset a = *inst.asset;
            a.id = scene::NextAssetId();
            a.mesh.texture = nullptr;
            inst.asset = std::make_shared<const scene::Asset>(std::move(a));
        }
        EXPECT_EQ(cards, 3) << "three card plants";
        EXPECT_GT(pixels(out, frame, scene::Category::kFruit), 1000) << "berries in view, frame " << i;
        const int leaf = pixels(out, frame, scene::Category::kPlant);
        const int opaque_leaf = pixels(renderer.Render(opaque), opaque, scene::Category::kPlant);
        std::printf("frame %lld: leaf pixels %d with alpha, %d as opaque cards; agreement depth %.5f coverage %.5f over %lld pixels\n",
                    static_cast<long long>(i), leaf, opaque_leaf, a.depth_fraction, a.coverage_fraction, static_cast<long long>(a.both));
        EXPECT_GT(opaque_leaf, 1.15 * leaf) << "frame " << i;
    }
}

// Frame 1 of scenes/foliage_cards.yaml when BERRYSYNTH_CAMERA_PICS names a folder
// (tools/camera-pictures): RGB | instance map | the instance map of the same cards made opaque,
// each 400 x 300 (ids coloured by a hash, background black), as foliage_cards_instances.png.
TEST(RendererTest, AlphaCardLeavesPictures) {
    const char* dir = std::getenv("BERRYSYNTH_CAMERA_PICS");
    if (dir == nullptr) GTEST_SKIP() << "set BERRYSYNTH_CAMERA_PICS to a folder to get pictures";
    std::filesystem::create_directories(dir);
    const scene::SceneSpec spec = scene::LoadSceneSpec(testing::SourceDir() / "scenes" / "foliage_cards.yaml");
    const scene::AssetLibrary assets(spec);
    Renderer renderer(2);
    const scene::FrameDescription frame = scene::SampleFrame(spec, assets, 1);
    scene::FrameDescription opaque = frame;
    for (scene::Instance& inst : opaque.instances) {
        if (inst.category != scene::Category::kPlant || !inst.asset->mesh.texture) continue;
        scene::Asset a = *inst.asset;
        a.id = scene::NextAssetId();
        a.mesh.texture = nullptr;
        inst.asset = std::make_shared<const scene::Asset>(std::move(a));
    }
    const auto coloured = [](const cv::Mat& ids) {
        cv::Mat out(ids.size(), CV_8UC3);
        for (int y = 0; y < ids.rows; ++y) {
            for (int x = 0; x < ids.cols; ++x) {
                const uint32_t id = ids.at<uint16_t>(y, x), h = id * 2654435761u;
                out.at<cv::Vec3b>(y, x) = id ? cv::Vec3b(60 + (h >> 8) % 196, 60 + (h >> 16) % 196, 60 + (h >> 24) % 196) : cv::Vec3b(0, 0, 0);
            }
        }
        return out;
    };
    const RenderedFrame out = renderer.Render(frame);
    std::vector<cv::Mat> panels = {out.color_bgr, coloured(out.instance_ids), coloured(renderer.Render(opaque).instance_ids)};
    for (cv::Mat& p : panels) cv::resize(p, p, cv::Size(400, 300), 0, 0, cv::INTER_AREA);
    cv::Mat strip;
    cv::hconcat(panels, strip);
    ASSERT_TRUE(cv::imwrite((std::filesystem::path(dir) / "foliage_cards_instances.png").string(), strip, {cv::IMWRITE_PNG_COMPRESSION, 9}));
}

TEST(RendererTest, ColourIsLitAndBackgroundIsSky) {
    Renderer renderer(1);
    scene::FrameDescription frame = AxisFrame();
    frame.instances.push_back(At(SphereAsset(0.03, 32, 48, 1), {0, 0, 0.4}, 1));
    const RenderedFrame out = renderer.Render(frame);
    const cv::Scalar berry = cv::mean(out.color_bgr, out.instance_ids == 1);
    const cv::Vec3b corner = out.color_bgr.at<cv::Vec3b>(0, 0);
    EXPECT_GT(berry[2], 2 * berry[1]);  // a red berry (with a white highlight): R well above G
    EXPECT_GT(corner[0], corner[2]);      // blue-ish sky: B above R
}

// A ball between the light and a wall at z = 0.5 darkens the wall where the ray from the light
// through the ball's centre meets it (directional: along the light; point: from its position),
// and nowhere else; `shadows: false` and the ray cast's depth and ids are unaffected.
TEST(RendererTest, LightsCastShadowsWhereTheGeometrySays) {
    Renderer renderer(2);
    const double f = 300, wall_z = 0.5, cx = 160, cy = 120;
    const Eigen::Vector3d ball(0, 0, 0.35);
    const auto pixel_x = [&](double x_m) { return static_cast<int>(std::lround(cx + f * x_m / wall_z)); };
    scene::Light directional;
    directional.direction_world = Eigen::Vector3d(0.6, 0, 1).normalized();
    directional.radiance = {2, 2, 2};
    scene::Light point;
    point.directional = false;
    point.position_world = {-0.2, 0, 0.05};
    point.radiance = {0.6f, 0.6f, 0.6f};
    // Where the ray through the ball's centre meets the wall.
    const double directional_x = ball.x() + (wall_z - ball.z()) * 0.6;
    const double point_x = point.position_world.x() + (ball - point.position_world).x() * (wall_z - point.position_world.z()) / (ball - point.position_world).z();
    for (const auto& [light, shadow_x] : {std::pair{directional, directional_x}, std::pair{point, point_x}}) {
        scene::FrameDescription frame = AxisFrame();
        frame.lights = {light};
        frame.instances.push_back(At(SphereAsset(0.03, 32, 48, 1), ball, 1));
        scene::Instance wall = At(SquareAsset(0.5, 2), {0, 0, wall_z}, 2);  // ground: receives shadows, casts none
        wall.category = scene::Category::kGround;
        frame.instances.push_back(wall);
        const RenderedFrame lit = renderer.Render(frame);
        frame.lights[0].shadows = false;
        const RenderedFrame unshadowed = renderer.Render(frame);
        const int sx = pixel_x(shadow_x), sy = static_cast<int>(cy);
        ASSERT_GT(sx, 200) << "the shadow must fall clear of the ball's own image";
        ASSERT_EQ(lit.instance_ids.at<uint16_t>(sy, sx), 2);
        const auto grey = [](const RenderedFrame& r, int x, int y) { return r.color_bgr.at<cv::Vec3b>(y, x)[1]; };
        EXPECT_LT(grey(lit, sx, sy), 0.6 * grey(unshadowed, sx, sy)) << "the wall behind the ball is in shadow at x = " << sx;
        // Beside the shadow (above it, and mirrored about the ball) the wall is lit as without shadows.
        for (const auto& [x, y] : {std::pair{sx, sy - 50}, std::pair{static_cast<int>(2 * cx) - sx, sy}}) {
            EXPECT_NEAR(grey(lit, x, y), grey(unshadowed, x, y), 1) << "lit wall at " << x << ", " << y;
        }
        EXPECT_EQ(cv::norm(lit.depth_m, unshadowed.depth_m, cv::NORM_INF), 0);
        EXPECT_EQ(cv::norm(lit.raster_depth_m, unshadowed.raster_depth_m, cv::NORM_INF), 0);
        // The ball's lit side does not shadow itself (no acne): it matches the unshadowed render.
        const cv::Mat ball_mask = lit.instance_ids == 1;
        EXPECT_NEAR(cv::mean(lit.color_bgr, ball_mask)[1], cv::mean(unshadowed.color_bgr, ball_mask)[1], 1.0);
    }
}

// A square of 2 * half_size_m facing the camera like SquareAsset(), its uvs over the whole of a 16x16
// texture whose left half (u < 0.5, the image's left) is transparent; null `texture` for none.
std::shared_ptr<const scene::Asset> HalfCard(double half_size_m, uint32_t id, bool texture) {
    scene::Asset a = *SquareAsset(half_size_m, id);
    a.mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    a.mesh.colors.assign(4, Eigen::Vector3f(0.1f, 0.5f, 0.1f));
    if (texture) {
        auto t = std::make_shared<scene::Texture>();
        t->width = t->height = 16;
        t->rgba.assign(4 * 16 * 16, 255);
        for (int y = 0; y < 16; ++y) {
            for (int x = 0; x < 8; ++x) t->rgba[4 * (16 * y + x) + 3] = 0;
        }
        a.mesh.texture = t;
    }
    return std::make_shared<const scene::Asset>(std::move(a));
}

// A half-transparent card at 0.4 m in front of a wall at 0.6 m: the rays through its clear half
// go on to the wall (id and depth), through the other half stop at the card; the same card
// without its texture is hit all over, so the alpha filter is what makes the hole. As a fruit,
// its unoccluded silhouette (the occlusion rays' filter) is the covered half: 75 x 150 px.
TEST(RendererTest, AlphaCardIsHitOnlyWhereItsTextureCovers) {
    Renderer renderer(2);
    for (const bool textured : {true, false}) {
        scene::FrameDescription frame = AxisFrame();
        frame.instances.push_back(At(HalfCard(0.1, textured ? 11 : 12, textured), {0, 0, 0.4}, 1));
        scene::Instance wall = At(SquareAsset(0.5, 13), {0, 0, 0.6}, 2);
        wall.category = scene::Category::kGround;
        frame.instances.push_back(wall);
        const RenderedFrame out = renderer.Render(frame);
        const int left = 160 - 40, right = 160 + 40, y = 120;
        EXPECT_EQ(out.instance_ids.at<uint16_t>(y, right), 1);
        EXPECT_NEAR(out.depth_m.at<float>(y, right), 0.4, 1e-4);
        EXPECT_EQ(out.instance_ids.at<uint16_t>(y, left), textured ? 2 : 1) << (textured ? "through the hole" : "no texture, no hole");
        EXPECT_NEAR(out.depth_m.at<float>(y, left), textured ? 0.6 : 0.4, 1e-4);
        const int card_pixels = cv::countNonZero(out.instance_ids == 1);
        EXPECT_NEAR(card_pixels, textured ? 75 * 150 : 150 * 150, 400);
        ASSERT_EQ(out.silhouettes.size(), 1u);
        EXPECT_NEAR(out.silhouettes[0].pixel_count, textured ? 75 * 150 : 150 * 150, 400);
    }
}

// Shadow rays go through a texture's holes as camera rays do, and the ground casts no shadow. A
// half-transparent card (opaque right half) at 0.3 m before a wall at 0.5 m, the light along
// (0.6, 0, 1): the shadow of its opaque half falls on the wall 0.12-0.17 m right of the centre
// (x = 0.145 m: pixel 247), that of its clear half 0.07-0.12 m (x = 0.095 m: pixel 217, beside
// the card's own image, which ends at pixel 210). Without its texture the card shadows both;
// as a ground instance, neither.
TEST(RendererTest, ShadowRaysPassTheHolesOfTexturesAndNotTheGround) {
    Renderer renderer(2);
    struct Case {
        bool textured;
        scene::Category category;
        bool hole_lit, opaque_lit;
    };
    for (const Case& c : {Case{true, scene::Category::kFruit, true, false}, Case{false, scene::Category::kFruit, false, false},
                          Case{false, scene::Category::kGround, true, true}}) {
        scene::FrameDescription frame = AxisFrame();
        frame.lights[0].direction_world = Eigen::Vector3d(0.6, 0, 1).normalized();
        scene::Instance card = At(HalfCard(0.05, c.textured ? 21 : 22, c.textured), {0, 0, 0.3}, 1);
        card.category = c.category;
        frame.instances.push_back(card);
        scene::Instance wall = At(SquareAsset(0.5, 23), {0, 0, 0.5}, 2);
        wall.category = scene::Category::kGround;
        frame.instances.push_back(wall);
        const RenderedFrame lit = renderer.Render(frame);
        frame.lights[0].shadows = false;
        const RenderedFrame unshadowed = renderer.Render(frame);
        const auto grey = [](const RenderedFrame& r, int x) { return r.color_bgr.at<cv::Vec3b>(120, x)[1]; };
        for (const auto& [x, expect_lit] : {std::pair{217, c.hole_lit}, std::pair{247, c.opaque_lit}}) {
            ASSERT_EQ(lit.instance_ids.at<uint16_t>(120, x), 2);
            if (expect_lit) {
                EXPECT_NEAR(grey(lit, x), grey(unshadowed, x), 1) << "lit at " << x << " (textured " << c.textured << ")";
            } else {
                EXPECT_LT(grey(lit, x), 0.6 * grey(unshadowed, x)) << "in shadow at " << x << " (textured " << c.textured << ")";
            }
        }
    }
}

// A 2:1 picture, red on its left half and blue on its right, behind a 4:3 frame: scaled to
// cover (by the height), centre-cut, so the colours meet at the middle column; the ball stays
// in front, instance ids and depth stay 0 behind; an undecodable file is bad input at the spec,
// after which the renderer renders on.
TEST(RendererTest, BackgroundImageCoversTheFrameBehindTheScene) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "berrysynth_backdrop_test";
    std::filesystem::create_directories(dir);
    cv::Mat picture(100, 200, CV_8UC3, cv::Scalar(0, 0, 200));
    picture.colRange(100, 200).setTo(cv::Scalar(200, 0, 0));
    ASSERT_TRUE(cv::imwrite((dir / "halves.png").string(), picture));
    Renderer renderer(1);
    scene::FrameDescription frame = AxisFrame();
    frame.instances.push_back(At(SphereAsset(0.03, 32, 48, 1), {0, 0, 0.4}, 1));
    frame.background_image = scene::FrameDescription::BackgroundImage{dir / "halves.png", {"spec.yaml", 3, 7}};
    const RenderedFrame out = renderer.Render(frame);
    EXPECT_EQ(out.color_bgr.at<cv::Vec3b>(5, 10), cv::Vec3b(0, 0, 200));
    EXPECT_EQ(out.color_bgr.at<cv::Vec3b>(235, 150), cv::Vec3b(0, 0, 200));
    EXPECT_EQ(out.color_bgr.at<cv::Vec3b>(5, 310), cv::Vec3b(200, 0, 0));
    EXPECT_EQ(out.color_bgr.at<cv::Vec3b>(235, 170), cv::Vec3b(200, 0, 0));
    EXPECT_EQ(out.instance_ids.at<uint16_t>(5, 10), 0);
    const cv::Scalar berry = cv::mean(out.color_bgr, out.instance_ids == 1);
    EXPECT_GT(berry[2], 2 * berry[1]);  // the ball is drawn over the picture

    std::ofstream(dir / "broken.png") << "not a png";
    frame.background_image->file = dir / "broken.png";
    try {
        renderer.Render(frame);
        ADD_FAILURE() << "no error for an undecodable background image";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), Error::Kind::kBadInput);
        EXPECT_EQ(std::string(e.what()), "spec.yaml:3:7: background.images: '" + (dir / "broken.png").string() +
                                             "' cannot be decoded; re-save it as PNG or JPEG or remove it from the folder");
    }
    // The error came from the raster while the ray cast ran beside it; the renderer goes on.
    frame.background_image->file = dir / "halves.png";
    EXPECT_EQ(renderer.Render(frame).color_bgr.at<cv::Vec3b>(5, 10), cv::Vec3b(0, 0, 200));
    std::filesystem::remove_all(dir);
}

// The berry close-up of scenes/pictures/berry_closeup.yaml under several lighting set-ups, each
// a set of spec overrides: sun with shadows | without | overcast | warm lamp | sun through a
// camera (exposure -0.5 EV, white balance 4300 K, vignetting, noise). Two strips when
// BERRYSYNTH_CAMERA_PICS names a folder (tools/camera-pictures): the frames scaled to
// 256 x 192, and the berry at full resolution (200 x 160 crops).
TEST(RendererTest, LightingPictures) {
    const char* dir = std::getenv("BERRYSYNTH_CAMERA_PICS");
    if (dir == nullptr) GTEST_SKIP() << "set BERRYSYNTH_CAMERA_PICS to a folder to get pictures";
    std::filesystem::create_directories(dir);
    const std::filesystem::path spec_file = testing::SourceDir() / "scenes" / "pictures" / "berry_closeup.yaml";
    const std::string sun = "{type: directional, direction: [0.5, 0.4, -1], temperature_k: 5500, intensity: 3";
    const std::vector<std::vector<std::pair<std::string, std::string>>> setups = {
        {},                                                            // sun with shadows
        {{"lights", "[" + sun + ", shadows: false}]"}},                 // the same without shadows
        {{"lights", "[]"}, {"ambient.intensity", "4"}},                 // overcast: sky only
        {{"lights", "[{type: point, position: [-0.15, -0.12, 0.12], temperature_k: 2700, intensity: 0.12}]"},
         {"ambient.intensity", "0.15"}},                                // a warm lamp low on the left
        {{"sensor", "{color: {exposure_ev: -0.5, white_balance_k: 4300, vignetting: 0.45, full_well_e: 800, read_noise_e: 5}}"}},
    };
    Renderer renderer(2);
    std::vector<cv::Mat> frames, closeups;
    for (const auto& setup : setups) {
        std::vector<scene::SpecOverride> overrides;
        for (const auto& [path, value] : setup) overrides.push_back({path, value, {"LightingPictures", 0, 0}});
        const scene::SceneSpec spec = scene::LoadSceneSpec(spec_file, overrides);
        const scene::AssetLibrary assets(spec);
        const RenderedFrame out = renderer.Render(scene::SampleFrame(spec, assets, 0));
        cv::Mat small;
        cv::resize(out.color_bgr, small, cv::Size(256, 192), 0, 0, cv::INTER_AREA);
        frames.push_back(small);
        // The berry (instance 1) at full resolution, 200 x 160 around its box's centre.
        const cv::Rect box = cv::boundingRect(out.instance_ids == 1);
        const cv::Point centre = (box.tl() + box.br()) / 2;
        const cv::Rect crop = cv::Rect(centre.x - 100, centre.y - 80, 200, 160) & cv::Rect(0, 0, out.color_bgr.cols, out.color_bgr.rows);
        cv::Mat closeup(160, 200, CV_8UC3, cv::Scalar(0, 0, 0));
        out.color_bgr(crop).copyTo(closeup(cv::Rect(0, 0, crop.width, crop.height)));
        closeups.push_back(closeup);
    }
    for (const auto& [name, panels] : {std::pair{"berry_lighting.png", frames}, std::pair{"berry_lighting_closeup.png", closeups}}) {
        cv::Mat strip;
        cv::hconcat(panels, strip);
        ASSERT_TRUE(cv::imwrite((std::filesystem::path(dir) / name).string(), strip, {cv::IMWRITE_PNG_COMPRESSION, 9}));
    }
}

}  // namespace
}  // namespace berrysynth::renderer
