// Loads any mesh file assimp reads into a berrysynth Mesh, with node transforms flattened.
//
// Coordinates are the file's own, after its node transforms, with two exceptions that follow
// Gazebo: a COLLADA file's <unit meter="..."> is applied and its <up_axis> is honoured, so the
// result is Z-up (Z_UP files keep their numbers, Y_UP files turn +Y into +Z). Other formats carry
// no unit berrysynth trusts (FBX is usually centimetres): the spec's `scale` converts them.
// A diffuse texture (OBJ map_Kd, COLLADA <diffuse><texture>, glTF baseColorTexture, a PLY's
// "comment TextureFile", embedded or next to the file) becomes Mesh::texture, sampled per pixel
// through the UVs (a PLY's per vertex or, MeshLab's and VCG's, per face corner) and multiplying
// the vertex colours (the material's diffuse colour where there are none). Its alpha is coverage
// (alpha < 128 a hole): its own, an MTL map_d's, or none where a glTF material's alphaMode is
// OPAQUE (its default). A file with several textures, or textured and untextured parts, gets an
// atlas of them (and of a white tile for the untextured parts); only a part whose UVs leave
// [0, 1], which an atlas cannot repeat, is sampled once per vertex into its vertex colours.
// A PLY's colours per face, where its vertices have none, are flat per face (PlyCorners).
// A normal map (glTF normalTexture, MTL norm, or MTL bump: a coloured one, or heights) becomes
// Mesh::normal_map in the same layout.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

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
// With `node` >= 0, only that node of MeshNodes' list (the file's root's child, or the root
// itself) and what lies below it, with its transforms.
MeshFile LoadMesh(const std::filesystem::path& path, const FileLoc& named_at, int node = -1);

// The names of the file's parts that `nodes: separate` makes instances of: the root node's
// children that hold triangles below them, in the file's order (the root itself, named as the
// file gives it, where it holds meshes of its own). Throws Error as LoadMesh does.
std::vector<std::string> MeshNodes(const std::filesystem::path& path, const FileLoc& named_at);

}  // namespace berrysynth::scene
