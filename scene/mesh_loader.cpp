#include "scene/mesh_loader.h"

#include "scene/color.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <Eigen/Geometry>
#include <cmath>
#include <fstream>

namespace berrysynth::scene {
namespace {

// The internal check assimp failed on this thread during LoadMesh (set by aiAssertViolation
// below): ReadFile and ApplyPostProcessing swallow the exception it throws and return no scene.
thread_local std::string failed_assimp_check;

// Colours in mesh files are sRGB by convention; the renderer shades in linear RGB.
Eigen::Vector3f Linear(float r, float g, float b) { return SrgbToLinear(Eigen::Vector3f(r, g, b)); }

Eigen::Vector3f MaterialColor(const aiScene* scene, const aiMesh* mesh) {
    aiColor4D diffuse(0.6f, 0.6f, 0.6f, 1.0f);
    if (mesh->mMaterialIndex < scene->mNumMaterials) {
        scene->mMaterials[mesh->mMaterialIndex]->Get(AI_MATKEY_COLOR_DIFFUSE, diffuse);
    }
    return Linear(diffuse.r, diffuse.g, diffuse.b);
}

}  // namespace
}  // namespace berrysynth::scene

// Debian builds assimp with ASSIMP_BUILD_DEBUG, so its internal checks (ai_assert) stay on and
// abort the process; malformed files reach them (a binary PLY with a mistyped property fails
// "numOut != pMesh->mNumFaces" in TriangulateProcess). libassimp exports this function and
// calls it through the PLT, so this definition replaces its own: the throw leaves the failed
// step, assimp returns no scene and LoadMesh reports the check as bad input.
namespace Assimp {
void aiAssertViolation(const char* expression, const char* file, int line) {
    berrysynth::scene::failed_assimp_check = std::string("'").append(expression) + "' failed at " + file + ":" + std::to_string(line);
    throw std::runtime_error(berrysynth::scene::failed_assimp_check);
}
}  // namespace Assimp

namespace berrysynth::scene {

Mesh LoadMesh(const std::filesystem::path& path, const FileLoc& named_at) {
    const std::string where = named_at.ToString() + ": mesh '" + path.string() + "'";
    // assimp 5.2's PLY reader never returns on a header without end_header (or on any garbage
    // named .ply), so such a file is refused before assimp sees it.
    if (path.extension() == ".ply" || path.extension() == ".PLY") {
        std::ifstream in(path, std::ios::binary);
        std::string head(64 * 1024, '\0');
        in.read(head.data(), static_cast<std::streamsize>(head.size()));
        head.resize(static_cast<size_t>(in.gcount()));
        if (head.rfind("ply", 0) != 0 || head.find("\nend_header") == std::string::npos) {
            ThrowBadInput(where + ": is not a PLY file (no 'ply' line first or no 'end_header' line); re-export it");
        }
    }
    Assimp::Importer importer;
    // PreTransformVertices flattens the node hierarchy with its transforms; points and lines
    // are dropped by SortByPType + the ignore flags.
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    const std::string reexport = "; re-export it as OBJ, PLY, STL, DAE, glTF or FBX with triangle faces and finite vertex positions";
    failed_assimp_check.clear();
    const auto unreadable = [&] {
        return where + (failed_assimp_check.empty() ? ": cannot be read: " + std::string(importer.GetErrorString())
                                                    : ": assimp could not read this mesh (internal check " + failed_assimp_check + ")") +
               reexport;
    };
    const aiScene* scene = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
    if (scene == nullptr) ThrowBadInput(unreadable());
    // Checked before post-processing: FindInvalidData would drop a mesh with a NaN vertex and
    // leave only "no meshes remaining".
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* in = scene->mMeshes[m];
        for (unsigned i = 0; i < in->mNumVertices; ++i) {
            const aiVector3D& v = in->mVertices[i];
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
                ThrowBadInput(where + ": vertex " + std::to_string(i) + " is not finite (NaN or infinite); repair the mesh");
            }
        }
    }
    scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                         aiProcess_PreTransformVertices | aiProcess_SortByPType |
                                         aiProcess_GenSmoothNormals | aiProcess_FindInvalidData);
    if (scene == nullptr) ThrowBadInput(unreadable());
    Mesh out;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* in = scene->mMeshes[m];
        if (!(in->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
        Mesh part;
        const Eigen::Vector3f fallback = MaterialColor(scene, in);
        for (unsigned i = 0; i < in->mNumVertices; ++i) {
            const aiVector3D& v = in->mVertices[i];
            // The file's node transforms can still overflow finite vertices.
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
                ThrowBadInput(where + ": vertex " + std::to_string(i) + " is not finite after the file's node transforms; repair the mesh");
            }
            part.positions.emplace_back(v.x, v.y, v.z);
            part.normals.push_back(in->HasNormals() ? Eigen::Vector3f(in->mNormals[i].x, in->mNormals[i].y, in->mNormals[i].z) : Eigen::Vector3f::UnitZ());
            part.colors.push_back(in->HasVertexColors(0) ? Linear(in->mColors[0][i].r, in->mColors[0][i].g, in->mColors[0][i].b) : fallback);
            if (in->HasTextureCoords(0)) part.uvs.emplace_back(in->mTextureCoords[0][i].x, in->mTextureCoords[0][i].y);
        }
        for (unsigned f = 0; f < in->mNumFaces; ++f) {
            const aiFace& face = in->mFaces[f];
            if (face.mNumIndices != 3) continue;
            part.triangles.emplace_back(face.mIndices[0], face.mIndices[1], face.mIndices[2]);
        }
        out.Append(part);
    }
    if (out.triangles.empty()) ThrowBadInput(where + ": has no triangles; export the surface, not just points or lines");
    double area = 0;
    for (const Eigen::Vector3i& t : out.triangles) {
        area += (out.positions[t[1]] - out.positions[t[0]]).cross(out.positions[t[2]] - out.positions[t[0]]).norm();
    }
    if (!(area > 0)) ThrowBadInput(where + ": all triangles have zero area; re-export the surface with its real vertex positions");
    return out;
}

}  // namespace berrysynth::scene
