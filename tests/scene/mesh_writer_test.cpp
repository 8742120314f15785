#include "scene/mesh_writer.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "scene/error.h"
#include "tests/test_paths.h"

namespace berrysynth::scene {
namespace {

// A tetrahedron with distinct colours, outward winding.
Mesh Tetrahedron(bool with_uvs) {
    Mesh m;
    m.positions = {{0, 0, 0}, {0.01f, 0, 0}, {0, 0.02f, 0}, {0, 0, 0.03f}};
    m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    m.colors = {{0, 0, 0}, {1, 1, 1}, {0.6f, 0.2158605f, 0.0031308f}, {1, 0, 0}};
    ComputeVertexNormals(m);
    if (with_uvs) m.uvs = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
    return m;
}

std::string ReadAll(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

float FloatAt(const std::string& bytes, size_t offset) {
    uint32_t u = 0;
    for (int i = 0; i < 4; ++i) u |= uint32_t(uint8_t(bytes[offset + i])) << (8 * i);
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

TEST(MeshWriterTest, PlyHeaderAndSize) {
    const std::filesystem::path path = testing::ScratchDir() / "tetra.ply";
    const Mesh m = Tetrahedron(true);
    WritePly(m, path, 1000.0);
    const std::string bytes = ReadAll(path);
    const std::string end = "end_header\n";
    const size_t header_size = bytes.find(end) + end.size();
    ASSERT_NE(bytes.find(end), std::string::npos);
    const std::string header = bytes.substr(0, header_size);
    EXPECT_EQ(header.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
    EXPECT_NE(header.find("element vertex 4\n"), std::string::npos);
    EXPECT_NE(header.find("property float x\nproperty float y\nproperty float z\n"
                          "property float nx\nproperty float ny\nproperty float nz\n"
                          "property uchar red\nproperty uchar green\nproperty uchar blue\n"),
              std::string::npos);
    EXPECT_NE(header.find("element face 4\nproperty list uchar int vertex_indices\n"),
              std::string::npos);
    // 6 floats + 3 bytes per vertex, a count byte + 3 ints per face.
    EXPECT_EQ(bytes.size(), header_size + 4 * 27 + 4 * 13);

    // Second vertex: position in millimetres, then its normal, then sRGB white.
    const size_t v1 = header_size + 27;
    EXPECT_FLOAT_EQ(FloatAt(bytes, v1), 10.0f);
    EXPECT_FLOAT_EQ(FloatAt(bytes, v1 + 4), 0.0f);
    EXPECT_FLOAT_EQ(FloatAt(bytes, v1 + 12), m.normals[1].x());
    EXPECT_EQ(uint8_t(bytes[v1 + 24]), 255);
    // Third vertex: linear 0.6 / 0.2159 / 0.0031308 encode to sRGB 203 / 128 / 10.
    const size_t v2 = header_size + 2 * 27;
    EXPECT_EQ(uint8_t(bytes[v2 + 24]), 203);
    EXPECT_EQ(uint8_t(bytes[v2 + 25]), 128);
    EXPECT_EQ(uint8_t(bytes[v2 + 26]), 10);
    // First face.
    const size_t f0 = header_size + 4 * 27;
    EXPECT_EQ(uint8_t(bytes[f0]), 3);
    EXPECT_EQ(uint8_t(bytes[f0 + 5]), 2);
    EXPECT_EQ(uint8_t(bytes[f0 + 9]), 1);
    EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
}

TEST(MeshWriterTest, ObjLines) {
    const std::filesystem::path dir = testing::ScratchDir();
    for (bool with_uvs : {true, false}) {
        const std::filesystem::path path = dir / (with_uvs ? "uv.obj" : "plain.obj");
        WriteObj(Tetrahedron(with_uvs), path);
        std::istringstream in(ReadAll(path));
        std::string line;
        int v = 0, vn = 0, vt = 0, f = 0;
        std::vector<std::string> faces;
        std::string second_vertex;
        while (std::getline(in, line)) {
            if (line.rfind("v ", 0) == 0 && ++v == 2) second_vertex = line;
            vn += line.rfind("vn ", 0) == 0;
            vt += line.rfind("vt ", 0) == 0;
            if (line.rfind("f ", 0) == 0) {
                ++f;
                faces.push_back(line);
            }
        }
        EXPECT_EQ(v, 4);
        EXPECT_EQ(vn, 4);
        EXPECT_EQ(vt, with_uvs ? 4 : 0);
        EXPECT_EQ(f, 4);
        EXPECT_EQ(second_vertex, "v 0.00999999978 0 0 1.0000 1.0000 1.0000");
        EXPECT_EQ(faces[0], with_uvs ? "f 1/1/1 3/3/3 2/2/2" : "f 1//1 3//3 2//2");
    }
}

TEST(MeshWriterTest, OverwritesAnExistingFile) {
    const std::filesystem::path path = testing::ScratchDir() / "m.ply";
    { std::ofstream(path) << "old contents that are longer than nothing"; }
    Mesh empty;
    WritePly(empty, path);
    const std::string bytes = ReadAll(path);
    EXPECT_NE(bytes.find("element vertex 0\n"), std::string::npos);
    EXPECT_EQ(bytes.find("old contents"), std::string::npos);
}

TEST(MeshWriterTest, UnwritablePathThrowsIoError) {
    const std::filesystem::path path = testing::ScratchDir() / "missing" / "m.ply";
    for (int format = 0; format < 2; ++format) {
        try {
            if (format == 0) {
                WritePly(Tetrahedron(false), path);
            } else {
                WriteObj(Tetrahedron(false), path);
            }
            ADD_FAILURE() << "no error";
        } catch (const Error& e) {
            EXPECT_EQ(e.kind(), Error::Kind::kIo);
            EXPECT_EQ(std::string(e.what()),
                      "cannot write " + path.string() + ": No such file or directory");
        }
    }
    EXPECT_FALSE(std::filesystem::exists(path.parent_path()));
}

}  // namespace
}  // namespace berrysynth::scene
