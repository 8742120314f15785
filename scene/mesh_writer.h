// Writes a Mesh as PLY (for the BOP toolkit and MeshLab) or OBJ (for a quick look in any viewer).
//
// Both write to "<path>.tmp" first and rename it over `path`, so a reader never sees a half-written
// file. The parent folder must exist. Failure throws berrysynth::Error (I/O):
// "cannot write <path>: <reason>".
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "scene/mesh.h"

namespace berrysynth::scene {

// Binary little-endian PLY: per vertex float x y z nx ny nz and uchar red green blue (colours
// sRGB-encoded from the mesh's linear RGB), then faces as "list uchar int vertex_indices".
// `scale` multiplies the positions (1000 writes millimetres, as the BOP toolkit wants); it must be
// positive and finite. UVs are not written. The mesh's normals and colours must be present.
void WritePly(const Mesh& mesh, const std::filesystem::path& path, double scale = 1.0);

// Wavefront OBJ: "v x y z r g b" (colours sRGB-encoded in [0, 1], the MeshLab convention), "vn",
// "vt" when the mesh has UVs, and "f" with 1-based v/vt/vn (v//vn without UVs). No material file.
void WriteObj(const Mesh& mesh, const std::filesystem::path& path);

// Binary glTF 2.0 (through assimp's exporter): positions, normals, linear vertex colours
// (COLOR_0, as glTF specifies), UVs when present, one material (with the mesh's texture, if any,
// embedded as PNG with alphaMode MASK, as LoadMesh keeps it); plus an empty node per entry of
// `empty_nodes` at that position (make-berry's "stem" and "tip", which LoadMesh reads back).
void WriteGlb(const Mesh& mesh, const std::filesystem::path& path,
              const std::vector<std::pair<std::string, Eigen::Vector3f>>& empty_nodes = {});

// One of the three by the extension of `path` (.ply, .obj, .glb; `empty_nodes` only reach a GLB).
// Any other extension is bad input: "<path>: unsupported extension '<ext>' (use .ply, .obj or .glb)",
// and so is .ply or .obj for a mesh with a texture.
void WriteMeshFile(const Mesh& mesh, const std::filesystem::path& path,
                   const std::vector<std::pair<std::string, Eigen::Vector3f>>& empty_nodes = {});

}  // namespace berrysynth::scene
