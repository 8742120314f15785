// libFuzzer target: the mesh loader wrapper (assimp behind scene/mesh_loader.cpp). The first
// byte picks the file extension, which picks assimp's importer; the rest is the file. Bad meshes
// must end in berrysynth::Error, never in a crash, a hang or a non-finite Mesh.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "scene/mesh_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size == 0) return 0;
    // The formats docs/scene-spec.md promises; assimp reads the file by its extension.
    static const char* const kExtensions[] = {".obj", ".ply", ".stl", ".off", ".dae", ".gltf", ".glb", ".fbx"};
    // The process id padded to a fixed width, so that the path's length does not vary between
    // runs (its length can change what assimp runs, and so what a fixed seed explores; two fresh
    // runs in one checkout then kept identical corpora, runs in another checkout still differ).
    char name[64];
    std::snprintf(name, sizeof name, "berrysynth_mesh_fuzz_%010d%s", static_cast<int>(getpid()), kExtensions[data[0] % std::size(kExtensions)]);
    const std::filesystem::path path = std::filesystem::temp_directory_path() / name;
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
    }
    try {
        const berrysynth::scene::Mesh mesh = berrysynth::scene::LoadMesh(path, {"fuzz.yaml", 1, 1}).mesh;
        for (const Eigen::Vector3f& p : mesh.positions) {
            if (!p.allFinite()) std::abort();  // LoadMesh promises finite vertices
        }
        for (const Eigen::Vector3i& t : mesh.triangles) {
            if ((t.array() < 0).any() || (t.array() >= static_cast<int>(mesh.positions.size())).any()) std::abort();
        }
    } catch (const berrysynth::Error&) {
    }
    std::filesystem::remove(path);
    return 0;
}
