// Loads any mesh file assimp reads into a berrysynth Mesh, with node transforms flattened.
#pragma once

#include <filesystem>

#include "scene/error.h"
#include "scene/mesh.h"

namespace berrysynth::scene {

// Throws Error naming `named_at` (where the spec names the file) and the file itself when the
// file is unreadable, has no triangles, has non-finite vertices or only degenerate triangles.
Mesh LoadMesh(const std::filesystem::path& path, const FileLoc& named_at);

}  // namespace berrysynth::scene
