#include "scene/mesh_loader.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/test_paths.h"

namespace berrysynth::scene {
namespace {

std::filesystem::path Fixture(const std::string& name) { return testing::SourceDir() / "tests" / "fixtures" / name; }

TEST(MeshLoaderTest, LoadsAnObj) {
    const Mesh mesh = LoadMesh(Fixture("tetra.obj"), {"spec.yaml", 3, 7});
    EXPECT_EQ(mesh.positions.size(), 4u);
    EXPECT_EQ(mesh.triangles.size(), 4u);
}

// Found by tools/fuzz (mesh target): a binary PLY with a mistyped property type ("fgoat") makes
// assimp 5.2's TriangulateProcess fail an internal check, whose default handler calls abort().
TEST(MeshLoaderTest, AssimpInternalCheckIsBadInputNotAbort) {
    const std::filesystem::path path = Fixture("mistyped_property.ply");
    try {
        LoadMesh(path, {"spec.yaml", 3, 7});
        ADD_FAILURE() << "no error for " << path;
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), Error::Kind::kBadInput);
        const std::string expected = "spec.yaml:3:7: mesh '" + path.string() + "': assimp could not read this mesh (internal check '";
        EXPECT_EQ(std::string(e.what()).rfind(expected, 0), 0u) << e.what();
    }
}

}  // namespace
}  // namespace berrysynth::scene
