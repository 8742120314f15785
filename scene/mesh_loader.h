// Loads any mesh file assimp reads into a berrysynth Mesh, with node transforms flattened.
//
// Coordinates are the file's own, after its node transforms, with two exceptions that follow
// Gazebo: a COLLADA file's <unit meter="..."> is applied and its <up_axis> is honoured, so the
// result is Z-up (Z_UP files keep their numbers, Y_UP files turn +Y into +Z). Other formats carry
// no unit berrysynth trusts (FBX is usually centimetres): the spec's `scale` converts them.
// A diffuse texture (OBJ map_Kd, glTF baseColorTexture, embedded or next to the file) is sampled
// at each vertex's UV into the vertex colour, since the renderer shades per-vertex colours;
// except a texture with transparent texels (alpha < 128: its own alpha, or an MTL map_d's, or a
// glTF texture whose material's alphaMode is MASK or BLEND) that all of the file's triangles use:
// that becomes Mesh::texture, colour and coverage per pixel in both render passes (a leaf card).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>

#include "scene/error.h"
#include "scene/mesh.h"

namespace berrysynth::scene {

struct MeshFile {
    Mesh mesh;
    // The origins of the file's empty nodes (nodes without meshes) named exactly "stem" and
    // "tip", in the mesh's coordinates; both or neither (one alone is an error).
    std::optional<Eigen::Vector3f> stem;
    std::optional<Eigen::Vector3f> tip;
};

// Throws Error naming `named_at` (where the spec names the file) and the file itself when the
// file is unreadable, has no triangles, has non-finite vertices or only degenerate triangles, names
// a texture that cannot be read (or an opacity map of another size than its diffuse map), or has one stem/tip node without the other or either twice.
MeshFile LoadMesh(const std::filesystem::path& path, const FileLoc& named_at);

}  // namespace berrysynth::scene
