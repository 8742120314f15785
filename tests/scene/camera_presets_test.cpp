#include "scene/camera_presets.h"

#include <gtest/gtest.h>

#include <fstream>

#include "scene/error.h"
#include "tests/test_paths.h"

namespace berrysynth::scene {
namespace {

// The reference's derived values (reference/camera_and_formats.md §1.3, or the §1.2 rule where
// the table has no row), with the allowed interval: the table gives a bracket for the D435/D455
// 640x480 depth stream, a single value elsewhere (±0.5°).
struct Expected {
    const char* camera;
    RealSenseStream stream;
    int width, height;
    double hfov_lo_deg, hfov_hi_deg, vfov_lo_deg, vfov_hi_deg;
    double f_px;     // the table's focal length, ±1 % (0: not in the table)
    double min_z_m;  // the table's Min-Z, ±0.01 m (0: not in the table or colour)
};

Expected Single(const char* camera, RealSenseStream stream, int w, int h, double hfov, double vfov,
                double f, double min_z) {
    return {camera, stream, w, h, hfov, hfov, vfov, vfov, f, min_z};
}

std::vector<Expected> ReferenceTable() {
    const auto D = RealSenseStream::kDepth;
    const auto C = RealSenseStream::kColor;
    std::vector<Expected> t = {
        Single("d415", D, 1280, 720, 65.8, 40.0, 989, 0.43),
        Single("d415", D, 848, 480, 65.5, 40.0, 659, 0),  // 2/3 of 1280x720 (§1.3 rule)
        Single("d415", D, 640, 480, 51.8, 40.0, 659, 0.29),
        Single("d435", D, 1280, 720, 89.0, 58.0, 650, 0.26),
        Single("d435", D, 848, 480, 88.8, 58.0, 433, 0),  // §2.1's f ≈ 433
        {"d435", D, 640, 480, 77, 79, 62, 63, 0, 0.16},
        Single("d455", D, 1280, 720, 89.0, 58.0, 650, 0.49),
        Single("d455", D, 848, 480, 88.8, 58.0, 433, 0),
        {"d455", D, 640, 480, 77, 79, 62, 63, 0, 0.30},
        Single("d415", C, 1280, 720, 69.4, 42.5, 925, 0),
        Single("d415", C, 848, 480, 69.0, 42.5, 0, 0),  // §1.2: fx, fy scale with the rows
        Single("d415", C, 640, 480, 54.9, 42.5, 616, 0),
        Single("d435", C, 1280, 720, 69.4, 42.5, 925, 0),
        Single("d435", C, 848, 480, 69.0, 42.5, 0, 0),
        Single("d435", C, 640, 480, 54.9, 42.5, 616, 0),
        Single("d455", C, 1280, 720, 90.0, 59.0, 635, 0),
        Single("d455", C, 848, 480, 90.0, 59.0, 0, 0),    // §1.2: scale with the columns
        Single("d455", C, 640, 480, 80.0, 64.0, 381, 0),  // table: 377-384
    };
    return t;
}

TEST(CameraPresetsTest, EveryPresetMatchesTheReference) {
    const auto table = ReferenceTable();
    EXPECT_EQ(table.size(), RealSenseCameraNames().size() * RealSenseResolutions().size() * 2);
    for (const Expected& e : table) {
        SCOPED_TRACE(std::string(e.camera) + " " + RealSenseStreamName(e.stream) + " " +
                     std::to_string(e.width) + "x" + std::to_string(e.height));
        const auto k = FindRealSenseIntrinsics(e.camera, e.stream, e.width, e.height);
        ASSERT_TRUE(k.has_value());
        EXPECT_EQ(k->width, e.width);
        EXPECT_EQ(k->height, e.height);
        EXPECT_DOUBLE_EQ(k->cx, (e.width - 1) / 2.0);
        EXPECT_DOUBLE_EQ(k->cy, (e.height - 1) / 2.0);
        EXPECT_DOUBLE_EQ(k->fx, k->fy);
        EXPECT_GE(k->HorizontalFovDeg(), e.hfov_lo_deg - 0.5);
        EXPECT_LE(k->HorizontalFovDeg(), e.hfov_hi_deg + 0.5);
        EXPECT_GE(k->VerticalFovDeg(), e.vfov_lo_deg - 0.5);
        EXPECT_LE(k->VerticalFovDeg(), e.vfov_hi_deg + 0.5);
        if (e.f_px > 0) {
            EXPECT_NEAR(k->fx, e.f_px, 0.01 * e.f_px);
        }
        for (double c : k->coeffs) EXPECT_EQ(c, 0.0);
        EXPECT_EQ(k->distortion, e.stream == RealSenseStream::kDepth
                                     ? DistortionModel::kBrownConrady
                                     : DistortionModel::kInverseBrownConrady);
        EXPECT_EQ(k->name,
                  std::string("realsense_") + e.camera + "_" + RealSenseStreamName(e.stream));
        EXPECT_FALSE(IntrinsicsProblem(*k).has_value());
        if (e.min_z_m > 0) {
            const auto cam = FindRealSenseCamera(e.camera);
            ASSERT_TRUE(cam.has_value());
            EXPECT_NEAR(cam->MinZM(k->fx), e.min_z_m, 0.01);
        }
    }
}

TEST(CameraPresetsTest, StereoFacts) {
    const auto d415 = FindRealSenseCamera("d415"), d435 = FindRealSenseCamera("D435"),
               d455 = FindRealSenseCamera("d455");
    ASSERT_TRUE(d415 && d435 && d455);
    EXPECT_DOUBLE_EQ(d415->baseline_m, 0.055);
    EXPECT_DOUBLE_EQ(d435->baseline_m, 0.050);
    EXPECT_DOUBLE_EQ(d455->baseline_m, 0.095);
    EXPECT_EQ(d435->disparity_search_px, 126);
    EXPECT_DOUBLE_EQ(d435->depth_unit_m, 0.001);
    EXPECT_DOUBLE_EQ(d435->max_range_m, 10.0);
    EXPECT_DOUBLE_EQ(d455->max_range_m, 6.0);
    // Colour left of the depth origin on the D415/D435, between the imagers on the D455.
    EXPECT_TRUE(d435->color_in_depth_m.isApprox(Eigen::Vector3d(-0.015, 0, 0)));
    EXPECT_TRUE(d415->color_in_depth_m.isApprox(Eigen::Vector3d(-0.015, 0, 0)));
    EXPECT_TRUE(d455->color_in_depth_m.isApprox(Eigen::Vector3d(0.059, 0, 0)));
    // The colour centre, seen from the depth frame, is where DepthFromColor() puts its origin.
    EXPECT_TRUE(
        (d435->DepthFromColor() * Eigen::Vector3d::Zero()).isApprox(d435->color_in_depth_m));
    EXPECT_TRUE((d435->ColorFromDepth() * d435->color_in_depth_m).isZero(1e-12));
    EXPECT_TRUE((d455->DepthFromRightImager() * Eigen::Vector3d::Zero())
                    .isApprox(Eigen::Vector3d(0.095, 0, 0)));
    // The D435 at 848x480: Min-Z = 433 * 0.05 / 126.
    const auto preset = FindRealSensePreset("d435", 640, 480, 848, 480);
    ASSERT_TRUE(preset.has_value());
    EXPECT_EQ(preset->color.width, 640);
    EXPECT_EQ(preset->depth.width, 848);
    EXPECT_NEAR(preset->MinZM(), 0.172, 0.001);
}

TEST(CameraPresetsTest, UnknownCameraOrResolution) {
    EXPECT_FALSE(FindRealSenseCamera("d405").has_value());
    EXPECT_FALSE(FindRealSenseIntrinsics("d435", RealSenseStream::kDepth, 1920, 1080).has_value());
    EXPECT_FALSE(FindRealSensePreset("d435", 640, 481).has_value());
    EXPECT_EQ(RealSenseCameraNames(), (std::vector<std::string>{"d415", "d435", "d455"}));
}

TEST(CameraPresetsTest, IntrinsicsProblems) {
    CameraIntrinsics k = *FindRealSenseIntrinsics("d435", RealSenseStream::kDepth, 848, 480);
    k.fx = -400;
    EXPECT_EQ(IntrinsicsProblem(k).value_or(""), "fx must be a positive focal length in pixels");
    k.fx = 433;
    k.cx = 900;
    EXPECT_EQ(IntrinsicsProblem(k).value_or(""),
              "the principal point's cx lies outside the image [-0.5, 848 - 0.5]; a centred one "
              "is (width - 1) / 2");
    k.cx = 423.5;
    // Barrel distortion this strong turns back at r = 0.82 (39° off axis); the image corner lies
    // at r = 1.1 in this wide camera.
    k.coeffs = {-0.5, 0, 0, 0, 0};
    ASSERT_TRUE(IntrinsicsProblem(k).has_value());
    EXPECT_NE(IntrinsicsProblem(k)->find("fold the image"), std::string::npos)
        << *IntrinsicsProblem(k);
    // Realistic D4xx colour coefficients are fine.
    k.coeffs = {0.12, -0.25, 0.001, -0.0008, 0.1};
    EXPECT_FALSE(IntrinsicsProblem(k).has_value()) << *IntrinsicsProblem(k);
    // The tail of k3 folds far outside a narrow camera's image: still fine.
    CameraIntrinsics narrow = *FindRealSenseIntrinsics("d415", RealSenseStream::kColor, 640, 480);
    narrow.coeffs = {0, 0, 0, 0, -0.5};
    EXPECT_FALSE(IntrinsicsProblem(narrow).has_value()) << *IntrinsicsProblem(narrow);
}

// ---- intrinsics files ---------------------------------------------------------------------------

const std::filesystem::path kName = "unit.json";

std::string ErrorOf(const std::string& text, RealSenseStream stream = RealSenseStream::kDepth) {
    try {
        ParseIntrinsics(text, kName, stream);
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), Error::Kind::kBadInput);
        return e.what();
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return "";
}

TEST(IntrinsicsFileTest, ReadsASingleStreamJson) {
    const std::string json = R"({
    "width": 848,
    "height": 480,
    "ppx": 424.337,
    "ppy": 241.323,
    "fx": 421.882,
    "fy": 421.5,
    "model": "Brown Conrady",
    "coeffs": [0, 0, 0, 0, 0]
})";
    const CameraIntrinsics k = ParseIntrinsics(json, kName, RealSenseStream::kDepth);
    EXPECT_EQ(k.width, 848);
    EXPECT_EQ(k.height, 480);
    EXPECT_DOUBLE_EQ(k.cx, 424.337);
    EXPECT_DOUBLE_EQ(k.cy, 241.323);
    EXPECT_DOUBLE_EQ(k.fx, 421.882);
    EXPECT_DOUBLE_EQ(k.fy, 421.5);
    EXPECT_EQ(k.distortion, DistortionModel::kBrownConrady);
    EXPECT_EQ(k.name, "unit_depth");
}

TEST(IntrinsicsFileTest, ReadsBothStreamsFromAFileOnDisk) {
    const std::filesystem::path file = testing::ScratchDir() / "d435_unit.json";
    std::ofstream(file) << "{\"color\": {\"width\": 640, \"height\": 480, \"ppx\": 321.2, "
                           "\"ppy\": 238.9, \"fx\": 615.1, \"fy\": 615.4, \"model\": "
                           "\"Inverse Brown Conrady\", \"coeffs\": [0.1, -0.2, 0.001, 0.002, "
                           "0.05], \"name\": \"lab_d435_color\"},\n"
                           "\t\"depth\": {\"width\": 848, \"height\": 480, \"ppx\": 424, \"ppy\": "
                           "240, \"fx\": 422, \"fy\": 422}}\n";
    const CameraIntrinsics c = LoadIntrinsicsFile(file, RealSenseStream::kColor);
    EXPECT_EQ(c.name, "lab_d435_color");
    EXPECT_EQ(c.distortion, DistortionModel::kInverseBrownConrady);
    EXPECT_DOUBLE_EQ(c.coeffs[0], 0.1);
    EXPECT_DOUBLE_EQ(c.coeffs[4], 0.05);
    EXPECT_DOUBLE_EQ(c.fy, 615.4);
    const CameraIntrinsics d = LoadIntrinsicsFile(file, RealSenseStream::kDepth);
    EXPECT_EQ(d.width, 848);
    EXPECT_EQ(d.name, "d435_unit_depth");
    EXPECT_EQ(d.distortion, DistortionModel::kBrownConrady);  // the depth stream's usual model
}

TEST(IntrinsicsFileTest, ReadsYamlWithRsEnumerateDevicesSpelling) {
    const std::string yaml =
        "Width: 1280\nHeight: 720\nPPX: 640.1\nPPY: 360.2\nFx: 910\nFy: 911\n"
        "Model: RS2_DISTORTION_MODIFIED_BROWN_CONRADY\nCoeffs: [0, 0, 0, 0, 0]\n";
    const CameraIntrinsics k = ParseIntrinsics(yaml, kName, RealSenseStream::kColor);
    EXPECT_EQ(k.width, 1280);
    EXPECT_DOUBLE_EQ(k.fy, 911);
    EXPECT_EQ(k.distortion, DistortionModel::kInverseBrownConrady);
}

const char* kDepth = "{width: 848, height: 480, ppx: 424, ppy: 240, fx: 422, fy: 422";

TEST(IntrinsicsFileTest, BadFilesSayWhereAndWhat) {
    EXPECT_EQ(ErrorOf(std::string(kDepth) + ", Fx: -3}"),
              "unit.json:1:65: duplicate key 'Fx' in depth intrinsics");
    std::string s = std::string(kDepth) + "}";
    s.replace(s.find("fx: 422"), 7, "fx: -4.");
    EXPECT_EQ(ErrorOf(s),
              "unit.json:1:51: depth intrinsics: fx must be a positive focal length in pixels");
    s = std::string(kDepth) + "}";
    s.replace(s.find("ppx: 424"), 8, "ppx: 900");
    EXPECT_EQ(ErrorOf(s),
              "unit.json:1:32: depth intrinsics: ppx lies outside the image [-0.5, 848 - 0.5]; "
              "librealsense measures it in pixels from the left edge");
    EXPECT_EQ(ErrorOf(std::string(kDepth) + ", coeffs: [-0.5, 0, 0, 0, 0]}"),
              "unit.json:1:73: depth intrinsics: the distortion coefficients fold the image (the "
              "lens model turns back on itself 39° off axis, inside the image); check their "
              "signs and order [k1, k2, p1, p2, k3]");
    EXPECT_EQ(ErrorOf(std::string(kDepth) + ", coeffs: [0, 0, 0, 0]}"),
              "unit.json:1:73: depth intrinsics: coeffs must be 5 numbers [k1, k2, p1, p2, k3]");
    EXPECT_EQ(ErrorOf(std::string(kDepth) + ", fov: 87}"),
              "unit.json:1:65: unknown key 'fov' in depth intrinsics (valid keys: width, height, "
              "ppx, ppy, fx, fy, model, coeffs, name)");
    EXPECT_EQ(ErrorOf("{width: 848, height: 480, ppx: 424, ppy: 240, fx: 422}"),
              "unit.json:1:1: depth intrinsics needs 'fy'");
    EXPECT_EQ(ErrorOf(std::string(kDepth) + ", model: ftheta}"),
              "unit.json:1:72: depth intrinsics: distortion model 'ftheta' is not supported by "
              "berrysynth (valid: None, Brown Conrady, Inverse Brown Conrady, Modified Brown "
              "Conrady)");
    EXPECT_EQ(ErrorOf(std::string(kDepth) + ", model: fisheye}"),
              "unit.json:1:72: depth intrinsics: distortion model 'fisheye' is unknown (valid: "
              "None, Brown Conrady, Inverse Brown Conrady, Modified Brown Conrady)");
    s = std::string(kDepth) + "}";
    s.replace(s.find("width: 848"), 10, "width: 0.5");
    EXPECT_EQ(
        ErrorOf(s),
        "unit.json:1:9: depth intrinsics: width must be a whole number in [1, 16384], not 0.5");
    EXPECT_EQ(ErrorOf("{\"width\": 848, \"height\": [}"),
              "unit.json:1:27: not a valid JSON or YAML intrinsics file: illegal flow end");
    EXPECT_EQ(ErrorOf("[1, 2]"),
              "unit.json: an intrinsics file must be a map of rs2_intrinsics fields (width, "
              "height, ppx, ppy, fx, fy, model, coeffs), or of 'color' and 'depth' to such maps");
    EXPECT_EQ(ErrorOf(""),
              "unit.json: an intrinsics file must be a map of rs2_intrinsics fields (width, "
              "height, ppx, ppy, fx, fy, model, coeffs), or of 'color' and 'depth' to such maps");
    EXPECT_EQ(ErrorOf("depth: " + std::string(kDepth) + "}", RealSenseStream::kColor),
              "unit.json:1:1: the file has no 'color' intrinsics");
    EXPECT_EQ(ErrorOf("{width: 64, height: 48, ppx: 31.5, ppy: 23.5, fx: 50, fy: 50e}"),
              "unit.json:1:59: depth intrinsics: fy must be a number, not '50e'");
}

// Focal lengths in metres or normalised by the image size are the usual mix-up; the image size
// limit cannot be raised, and the message says so.
TEST(IntrinsicsFileTest, ImpossibleValuesInAFileOnDiskAreRefused) {
    const std::filesystem::path file = testing::ScratchDir() / "normalised_unit.json";
    std::ofstream(file) << "{\"width\": 848, \"height\": 480, \"ppx\": 424, \"ppy\": 240,\n"
                           " \"fx\": 0.62, \"fy\": 0.62}\n";
    try {
        LoadIntrinsicsFile(file, RealSenseStream::kDepth);
        ADD_FAILURE() << "fx = 0.62 px was accepted";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), Error::Kind::kBadInput);
        EXPECT_EQ(std::string(e.what()),
                  file.string() + ":2:8: depth intrinsics: fx must be at least 1 pixel (librealsense "
                                  "gives focal lengths in pixels, not metres or normalised units)");
    }
    std::string s = std::string(kDepth) + "}";
    s.replace(s.find("fy: 422"), 7, "fy: 0.5");
    EXPECT_EQ(ErrorOf(s),
              "unit.json:1:60: depth intrinsics: fy must be at least 1 pixel (librealsense gives "
              "focal lengths in pixels, not metres or normalised units)");
    s = std::string(kDepth) + "}";
    s.replace(s.find("width: 848"), 10, "width: 100000");
    EXPECT_EQ(ErrorOf(s),
              "unit.json:1:9: depth intrinsics: width 100000 is above the limit of 16384 pixels, "
              "which cannot be raised: it is the largest image Mesa's OSMesa renders");
}

TEST(IntrinsicsFileTest, MissingFile) {
    const std::filesystem::path file = testing::ScratchDir() / "nope.json";
    try {
        LoadIntrinsicsFile(file, RealSenseStream::kDepth);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), Error::Kind::kBadInput);
        EXPECT_EQ(std::string(e.what()),
                  file.string() + ": cannot read the intrinsics file (does it exist?)");
    }
}

}  // namespace
}  // namespace berrysynth::scene
