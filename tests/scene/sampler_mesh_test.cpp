// Mesh fruit groups that draw their mesh per instance (fruit[].mesh.choice, fruit[].library) and
// their material (fruit[].material), and plants' materials (foliage[].roughness, .specular).
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "scene/color.h"
#include "scene/sampler.h"
#include "tests/test_paths.h"

namespace berrysynth::scene {
namespace {

namespace fs = std::filesystem;

// A closed box `x` by `y` by `z` (mesh units) centred on the origin, faces wound outward.
std::string BoxObj(double x, double y, double z) {
    std::string obj;
    for (int i = 0; i < 8; ++i) {
        obj += "v " + std::to_string((i & 1 ? 0.5 : -0.5) * x) + " " +
               std::to_string((i & 2 ? 0.5 : -0.5) * y) + " " +
               std::to_string((i & 4 ? 0.5 : -0.5) * z) + "\n";
    }
    obj += "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
    return obj;
}

const char* const kHead = R"(
seed: 3
camera:
  intrinsics: {width: 64, height: 48, fx: 60, fy: 60}
  look_at: {eye: [0, -0.6, 0.1], target: [0, 0, 0.1]}
)";

// A folder with small.obj (2 cm long), big.obj (4 cm) and the spec `text` in it.
SceneSpec SpecIn(const fs::path& dir, const std::string& text) {
    testing::Spit(dir / "small.obj", BoxObj(0.01, 0.01, 0.02));
    testing::Spit(dir / "big.obj", BoxObj(0.02, 0.02, 0.04));
    testing::Spit(dir / "spec.yaml", kHead + text);
    return LoadSceneSpec(dir / "spec.yaml");
}

std::string LoadError(const fs::path& dir, const std::string& text) {
    try {
        const AssetLibrary assets(SpecIn(dir, text));
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

std::vector<const Instance*> Fruit(const FrameDescription& f) {
    std::vector<const Instance*> fruit;
    for (const Instance& inst : f.instances) {
        if (inst.category == Category::kFruit) fruit.push_back(&inst);
    }
    return fruit;
}

const std::string kAxis = "    stem: [0, 0, 0.01]\n    tip: [0, 0, -0.01]\n";
const std::string kWide = "    position: [{uniform: [-0.3, 0.3]}, {uniform: [-0.3, 0.3]}, 0.1]\n";

// Each instance draws its mesh with the choice's weights; the annotation's asset is its file.
TEST(SamplerMeshTest, MeshChoiceFollowsItsWeightsPerInstance) {
    const fs::path dir = testing::ScratchDir();
    const SceneSpec spec = SpecIn(dir, "fruit:\n  - count: 5\n"
                                       "    mesh: {choice: [small.obj, big.obj], weights: [1, 3]}\n" +
                                           kAxis + kWide);
    const AssetLibrary assets(spec);
    ASSERT_EQ(assets.MeshFruit(0).size(), 2u);
    std::map<std::string, int> drawn;
    std::map<std::string, double> length;
    constexpr int kFrames = 300;
    for (int i = 0; i < kFrames; ++i) {
        const FrameDescription f = SampleFrame(spec, assets, i);
        for (const Instance* fruit : Fruit(f)) {
            ++drawn[fruit->asset->name];
            length[fruit->asset->name] = fruit->asset->fruit.length_m;
        }
    }
    ASSERT_EQ(drawn.size(), 2u);
    const double n = 5 * kFrames;
    // 1500 draws: the share's standard deviation is 0.011; 4 of them.
    EXPECT_NEAR(drawn["big.obj"] / n, 0.75, 0.045);
    EXPECT_EQ(drawn["small.obj"] + drawn["big.obj"], n);
    EXPECT_NEAR(length["small.obj"], 0.02, 1e-6);  // the spec's axis, in each mesh's units
    EXPECT_NEAR(length["big.obj"], 0.02, 1e-6);
}

// A choice of one mesh draws nothing: the frame is the plain mesh's, and so are its neighbours'.
TEST(SamplerMeshTest, OneMeshDrawsNothingAndMovesNoFruit) {
    const std::string other = "  - count: 3\n    mesh: big.obj\n" + kAxis + kWide;
    const auto poses = [&](const std::string& mesh) {
        const fs::path dir = testing::ScratchDir();
        const SceneSpec spec = SpecIn(dir, "fruit:\n  - count: 2\n    mesh: " + mesh + "\n" +
                                               kAxis + kWide + other);
        const AssetLibrary assets(spec);
        std::vector<Eigen::Matrix4d> out;
        for (int i = 0; i < 5; ++i) {
            const FrameDescription f = SampleFrame(spec, assets, i);
            for (const Instance* fruit : Fruit(f)) {
                out.push_back(fruit->world_from_object.matrix());
            }
        }
        return out;
    };
    EXPECT_EQ(poses("small.obj"), poses("{choice: [small.obj]}"));
}

// Library lines: meshes relative to the library, each with its stem, tip and scale; the spec's
// scale overrides theirs. The asset is named relative to the spec.
TEST(SamplerMeshTest, LibraryMeshesLoadWithTheirAxisAndScale) {
    const fs::path dir = testing::ScratchDir();
    fs::create_directories(dir / "lib");
    testing::Spit(dir / "lib" / "a.obj", BoxObj(0.01, 0.01, 0.02));
    testing::Spit(dir / "lib" / "b.obj", BoxObj(10, 10, 20));  // millimetres
    testing::Spit(dir / "lib" / "library.jsonl",
                  "{\"mesh\":\"a.obj\",\"shape\":\"conical\",\"stem\":[0,0,0.01],"
                  "\"tip\":[0,0,-0.01]}\n"
                  "\n"
                  "{\"mesh\":\"b.obj\",\"stem\":[0,0,10],\"tip\":[0,0,-10],\"scale\":0.001}\n");
    const std::string group = "fruit:\n  - count: 4\n    library: lib/library.jsonl\n" + kWide;
    const SceneSpec spec = SpecIn(dir, group);
    ASSERT_EQ(spec.fruit[0].meshes.size(), 2u);
    const AssetLibrary assets(spec);
    std::map<std::string, double> length;
    for (int i = 0; i < 20; ++i) {
        const FrameDescription f = SampleFrame(spec, assets, i);
        for (const Instance* fruit : Fruit(f)) {
            length[fruit->asset->name] = fruit->asset->fruit.length_m;
        }
    }
    ASSERT_EQ(length.size(), 2u);
    EXPECT_NEAR(length["lib/a.obj"], 0.02, 1e-6);
    EXPECT_NEAR(length["lib/b.obj"], 0.02, 1e-6);  // 20 mm at the line's scale
    const SceneSpec scaled = SpecIn(dir, group + "    scale: 0.002\n");
    const AssetLibrary scaled_assets(scaled);
    EXPECT_NEAR(scaled_assets.MeshFruit(0)[0]->fruit.length_m, 0.02 * 0.002, 1e-9);
    EXPECT_NEAR(scaled_assets.MeshFruit(0)[1]->fruit.length_m, 0.04, 1e-6);
}

TEST(SamplerMeshTest, BadMeshesFailAtLoadNamingTheLibraryLine) {
    const fs::path dir = testing::ScratchDir();
    testing::Spit(dir / "lib.jsonl", "{\"mesh\":\"small.obj\",\"stem\":[0,0,0.01],"
                                     "\"tip\":[0,0,-0.01]}\n{\"mesh\":\"big.obj\"}\n");
    testing::Spit(dir / "bad.jsonl", "{\"mesh\":\"small.obj\"}\n{\"mesh\": small.obj}\n");
    const std::string end = "\n    position: [0, 0, 0.1]\n";
    EXPECT_NE(LoadError(dir, "fruit:\n  - library: lib.jsonl" + end)
                  .find("spec.yaml:7:14: library 'lib.jsonl' line 2: mesh '"),
              std::string::npos);
    EXPECT_NE(LoadError(dir, "fruit:\n  - library: bad.jsonl" + end)
                  .find("spec.yaml:7:14: library 'bad.jsonl' line 2: not JSON at column 10"),
              std::string::npos);
    EXPECT_NE(LoadError(dir, "fruit:\n  - mesh: {choice: [small.obj, gone.obj]}" + end)
                  .find("spec.yaml:7:32: mesh file 'gone.obj' not found"),
              std::string::npos);
    EXPECT_NE(LoadError(dir, "fruit:\n  - mesh: {choice: [small.obj], weights: [1, 2]}" + end)
                  .find("fruit[].mesh.weights must list one number per mesh"),
              std::string::npos);
    EXPECT_NE(LoadError(dir, "fruit:\n  - mesh: small.obj\n    material: {roughness: 1.5}" + end)
                  .find("fruit[].material.roughness"),
              std::string::npos);
    EXPECT_NE(LoadError(dir, "fruit:\n  - procedural: {}\n    material: {roughness: 0.5}" + end)
                  .find("'material' belongs to a mesh fruit"),
              std::string::npos);
}

// fruit[].material: drawn per instance, recorded with it, from a stream of its own.
TEST(SamplerMeshTest, MaterialIsDrawnPerInstanceRecordedAndMovesNoFruit) {
    const fs::path dir = testing::ScratchDir();
    const std::string group = "fruit:\n  - count: 4\n    mesh: small.obj\n" + kAxis + kWide;
    const SceneSpec plain = SpecIn(dir, group);
    const SceneSpec drawn = SpecIn(dir, group + "    material: {roughness: {uniform: [0.2, 0.6]}, "
                                                "specular: 0.3}\n");
    const AssetLibrary plain_assets(plain), drawn_assets(drawn);
    double sum = 0, lowest = 1, highest = 0;
    int n = 0;
    for (int i = 0; i < 100; ++i) {
        const FrameDescription a = SampleFrame(plain, plain_assets, i);
        const FrameDescription b = SampleFrame(drawn, drawn_assets, i);
        const auto fa = Fruit(a), fb = Fruit(b);
        ASSERT_EQ(fa.size(), fb.size());
        for (size_t k = 0; k < fa.size(); ++k) {
            EXPECT_EQ(fa[k]->world_from_object.matrix(), fb[k]->world_from_object.matrix());
            EXPECT_FALSE(fa[k]->material.roughness);
            EXPECT_TRUE(fa[k]->numbers.empty());
            ASSERT_TRUE(fb[k]->material.roughness && fb[k]->material.specular);
            EXPECT_FLOAT_EQ(*fb[k]->material.specular, 0.3f);
            const double r = *fb[k]->material.roughness;
            using Numbers = std::vector<std::pair<std::string, double>>;
            EXPECT_EQ(fb[k]->numbers, (Numbers{{"roughness", r}, {"specular", 0.3f}}));
            sum += r;
            lowest = std::min(lowest, r);
            highest = std::max(highest, r);
            ++n;
        }
    }
    ASSERT_EQ(n, 400);
    // Uniform on [0.2, 0.6]: mean 0.4, standard deviation 0.115 / sqrt(400) = 0.006.
    EXPECT_NEAR(sum / n, 0.4, 0.025);
    EXPECT_GE(lowest, 0.2);
    EXPECT_LE(highest, 0.6);
    EXPECT_LT(lowest, 0.22);
    EXPECT_GT(highest, 0.58);
}

// fruit[].material.translucency and fruit[].procedural.translucency: drawn per instance after
// the rest of the appearance, recorded only when given, moving no fruit and no other draw.
TEST(SamplerMeshTest, TranslucencyIsDrawnPerInstanceAndRecordedOnlyWhenGiven) {
    const fs::path dir = testing::ScratchDir();
    using Numbers = std::vector<std::pair<std::string, double>>;
    for (const std::string group : {"fruit:\n  - count: 3\n    mesh: small.obj\n" + kAxis + kWide,
                                    "fruit:\n  - count: 3\n" + kWide + "    procedural: {lod: 0.05"}) {
        const bool procedural = group.find("procedural") != std::string::npos;
        const auto with = [&](const std::string& keys) {
            if (procedural) return SpecIn(dir, group + (keys.empty() ? "" : ", " + keys) + "}\n");
            return SpecIn(dir, group + (keys.empty() ? "" : "    material: {" + keys + "}\n"));
        };
        const SceneSpec plain = with(""), zero = with("translucency: 0"),
                        drawn = with("roughness: 0.4, translucency: {uniform: [0.2, 0.8]}");
        const SceneSpec rough = with("roughness: 0.4");
        const AssetLibrary plain_assets(plain), zero_assets(zero), drawn_assets(drawn), rough_assets(rough);
        for (int i = 0; i < 10; ++i) {
            const FrameDescription a = SampleFrame(plain, plain_assets, i), z = SampleFrame(zero, zero_assets, i),
                                   d = SampleFrame(drawn, drawn_assets, i), r = SampleFrame(rough, rough_assets, i);
            const auto fa = Fruit(a), fz = Fruit(z), fd = Fruit(d), fr = Fruit(r);
            for (const Instance& inst : d.instances) {
                if (inst.category != Category::kFruit) EXPECT_EQ(inst.material.translucency, 0) << "a stalk stays opaque";
            }
            ASSERT_EQ(fa.size(), 3u);
            ASSERT_EQ(fz.size(), 3u);
            ASSERT_EQ(fd.size(), 3u);
            ASSERT_EQ(fr.size(), 3u);
            for (size_t k = 0; k < 3; ++k) {
                EXPECT_EQ(fa[k]->world_from_object.matrix(), fz[k]->world_from_object.matrix()) << procedural;
                EXPECT_EQ(fr[k]->world_from_object.matrix(), fd[k]->world_from_object.matrix()) << procedural;
                EXPECT_EQ(fa[k]->material.translucency, 0);
                EXPECT_TRUE(fa[k]->numbers.empty());
                EXPECT_EQ(fz[k]->material.translucency, 0);
                EXPECT_EQ(fz[k]->numbers, (Numbers{{"translucency", 0}}));
                const float t = fd[k]->material.translucency;
                EXPECT_GE(t, 0.2f);
                EXPECT_LE(t, 0.8f);
                // The roughness as drawn without translucency: translucency draws after it.
                Numbers expected = fr[k]->numbers;
                expected.emplace_back("translucency", t);
                EXPECT_EQ(fd[k]->numbers, expected) << procedural;
            }
        }
    }
    EXPECT_NE(LoadError(dir, "fruit:\n  - mesh: small.obj\n    material: {translucency: 1.5}\n" + kAxis + kWide)
                  .find("fruit[].material.translucency must lie in [0, 1], not 1.5"),
              std::string::npos);
}

// fruit[].material's colours: drawn per instance, each drawn channel recorded with the fruit.
TEST(SamplerMeshTest, MaterialColorAndTintAreDrawnPerInstanceAndRecorded) {
    const fs::path dir = testing::ScratchDir();
    const SceneSpec spec = SpecIn(dir, "fruit:\n  - count: 4\n    mesh: small.obj\n" + kAxis + kWide +
                                           "    material: {color: [{uniform: [0.2, 0.8]}, 0.5, 1], "
                                           "tint: [1, {choice: [0.5, 1]}, 1]}\n");
    const AssetLibrary assets(spec);
    double sum = 0;
    int n = 0, half = 0;
    for (int i = 0; i < 100; ++i) {
        const FrameDescription f = SampleFrame(spec, assets, i);
        for (const Instance* fruit : Fruit(f)) {
            ASSERT_EQ(fruit->numbers.size(), 2u);
            EXPECT_EQ(fruit->numbers[0].first, "color.0");
            EXPECT_EQ(fruit->numbers[1].first, "tint.1");
            const double red = fruit->numbers[0].second, green_tint = fruit->numbers[1].second;
            ASSERT_TRUE(fruit->material.color);
            // Linear: sRGB 1 is 1, 0.5 is 0.214; the drawn red is converted likewise.
            EXPECT_FLOAT_EQ(fruit->material.color->z(), 1);
            EXPECT_NEAR(fruit->material.color->y(), 0.214, 1e-3);
            EXPECT_NEAR(fruit->material.color->x(), SrgbToLinear(red), 1e-6);
            EXPECT_TRUE(green_tint == 0.5 || green_tint == 1) << green_tint;
            EXPECT_NEAR(fruit->material.tint.y(), SrgbToLinear(green_tint), 1e-6);
            EXPECT_EQ(fruit->material.tint.x(), 1);
            sum += red;
            half += green_tint == 0.5;
            ++n;
        }
    }
    ASSERT_EQ(n, 400);
    EXPECT_NEAR(sum / n, 0.5, 0.04);  // uniform on [0.2, 0.8]: the mean's deviation is 0.009
    EXPECT_NEAR(half / 400.0, 0.5, 0.1);  // the choice's share: deviation 0.025
}

// foliage[].roughness and .specular: each plant instance's own, over the generator's material.
TEST(SamplerMeshTest, FoliageMaterialIsDrawnPerPlant) {
    const fs::path dir = testing::ScratchDir();
    const std::string plants = "foliage:\n  - count: 3\n    leaf_count: 4\n    lod: 0\n"
                               "    variants: 1\n    position: [{uniform: [-0.3, 0.3]}, 0, 0]\n";
    const std::string fruit = "fruit:\n  - mesh: small.obj\n" + kAxis + "    position: [0, -0.2, 0.3]\n";
    const SceneSpec plain = SpecIn(dir, plants + fruit);
    const SceneSpec drawn = SpecIn(dir, plants + "    roughness: {uniform: [0.7, 0.9]}\n"
                                                 "    specular: 0.01\n" + fruit);
    const AssetLibrary plain_assets(plain), drawn_assets(drawn);
    std::vector<float> roughness;
    for (int i = 0; i < 10; ++i) {
        const FrameDescription a = SampleFrame(plain, plain_assets, i);
        const FrameDescription b = SampleFrame(drawn, drawn_assets, i);
        ASSERT_EQ(a.instances.size(), b.instances.size());
        for (size_t k = 0; k < a.instances.size(); ++k) {
            EXPECT_EQ(a.instances[k].world_from_object.matrix(), b.instances[k].world_from_object.matrix());
            if (b.instances[k].category != Category::kPlant) continue;
            EXPECT_FALSE(a.instances[k].material.roughness);
            ASSERT_TRUE(b.instances[k].material.roughness && b.instances[k].material.specular);
            EXPECT_FLOAT_EQ(*b.instances[k].material.specular, 0.01f);
            EXPECT_EQ(a.instances[k].asset->mesh.material.roughness, 0.5f);  // the generator's
            roughness.push_back(*b.instances[k].material.roughness);
        }
    }
    ASSERT_EQ(roughness.size(), 30u);
    double sum = 0;
    for (float r : roughness) {
        EXPECT_GE(r, 0.7f);
        EXPECT_LE(r, 0.9f);
        sum += r;
    }
    EXPECT_NEAR(sum / 30, 0.8, 0.04);  // standard deviation of the mean: 0.0105
    EXPECT_NE(roughness[0], roughness[1]);  // one plant variant, each instance its own
}

}  // namespace
}  // namespace berrysynth::scene
