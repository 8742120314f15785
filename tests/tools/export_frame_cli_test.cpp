#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "scene/sampler.h"
#include "tests/test_paths.h"
#include "tests/tools/cli.h"

namespace berrysynth::testing {
namespace {

namespace fs = std::filesystem;

// The first vertex of a binary PLY written by scene::WritePly (x y z are its first properties).
Eigen::Vector3f FirstPlyVertex(const fs::path& p) {
    const std::string ply = Slurp(p);
    const size_t body = ply.find("end_header\n");
    EXPECT_NE(body, std::string::npos) << p;
    float xyz[3] = {};
    std::memcpy(xyz, ply.data() + body + std::strlen("end_header\n"), sizeof xyz);
    return {xyz[0], xyz[1], xyz[2]};
}

TEST(ExportFrameCliTest, WritesEveryInstanceInWorldCoordinatesAndTheCamera) {
    const fs::path out = ScratchDir() / "frame";
    const CommandResult r = RunBerrysynth("export-frame scenes/demo.yaml --frame 2 -o '" + out.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.output;

    // The same frame as render samples it: the oracle for what the files must hold.
    const scene::SceneSpec spec = scene::LoadSceneSpec(SourceDir() / "scenes/demo.yaml");
    const scene::AssetLibrary assets(spec);
    const scene::FrameDescription frame = scene::SampleFrame(spec, assets, 2);

    const nlohmann::json json = nlohmann::json::parse(Slurp(out / "frame.json"));
    ASSERT_EQ(json["instances"].size(), frame.instances.size());
    ASSERT_EQ(frame.instances.size(), 7u);  // six berries and the ground
    for (const nlohmann::json& inst : json["instances"]) {
        EXPECT_TRUE(fs::is_regular_file(out / inst["mesh"].get<std::string>())) << inst.dump();
    }
    const scene::Instance& berry = frame.instances[3];
    ASSERT_EQ(json["instances"][3]["id"], berry.instance_id);
    const Eigen::Vector3d expected = berry.world_from_object * berry.asset->mesh.positions[0].cast<double>();
    const Eigen::Vector3f found = FirstPlyVertex(out / json["instances"][3]["mesh"].get<std::string>());
    EXPECT_LT((found.cast<double>() - expected).norm(), 1e-6) << found.transpose() << " vs " << expected.transpose();
    EXPECT_GT((berry.asset->mesh.positions[0].cast<double>() - expected).norm(), 0.01);  // really moved

    EXPECT_EQ(json["camera"]["width"], 640);
    EXPECT_EQ(json["camera"]["fx"], 616.0);
    EXPECT_EQ(json["camera"]["cy"], 239.5);
    for (int row = 0; row < 4; ++row) {
        for (int col = 0; col < 4; ++col) {
            EXPECT_DOUBLE_EQ(json["world_from_camera"][row][col].get<double>(), frame.world_from_camera.matrix()(row, col));
        }
    }
    ASSERT_EQ(json["lights"].size(), 2u);
    EXPECT_EQ(json["lights"][0]["type"], "directional");
    EXPECT_EQ(json["lights"][1]["type"], "point");
    EXPECT_FLOAT_EQ(json["background"][1].get<float>(), frame.background.y());
}

}  // namespace
}  // namespace berrysynth::testing
