#include "scene/mesh_loader.h"

#include "scene/color.h"

#include <assimp/GltfMaterial.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string_view>
#include <vector>

namespace berrysynth::scene {
namespace {

// The internal check assimp failed on this thread during LoadMesh (set by aiAssertViolation
// below): ReadFile and ApplyPostProcessing swallow the exception it throws and return no scene.
thread_local std::string failed_assimp_check;

// Colours in mesh files are sRGB by convention, except glTF's vertex colours and base colour
// factor, which its specification makes linear (its textures are sRGB); the renderer shades in
// linear RGB.
Eigen::Vector3f Linear(float r, float g, float b) { return SrgbToLinear(Eigen::Vector3f(r, g, b)); }
Eigen::Vector3f FileColor(float r, float g, float b, bool linear) { return linear ? Eigen::Vector3f(r, g, b) : Linear(r, g, b); }

Eigen::Vector3f MaterialColor(const aiScene* scene, const aiMesh* mesh, bool linear) {
    aiColor4D diffuse(0.6f, 0.6f, 0.6f, 1.0f);
    if (mesh->mMaterialIndex < scene->mNumMaterials) {
        scene->mMaterials[mesh->mMaterialIndex]->Get(AI_MATKEY_COLOR_DIFFUSE, diffuse);
    }
    return FileColor(diffuse.r, diffuse.g, diffuse.b, linear);
}

// 8-bit BGRA of an image as imread gives it (grey, grey and alpha, BGR or BGRA; 8 or 16 bits).
cv::Mat ToBgra(cv::Mat image) {
    if (image.depth() == CV_16U) image.convertTo(image, CV_8U, 1.0 / 257);
    std::vector<cv::Mat> c;
    cv::split(image, c);
    const cv::Mat opaque(image.size(), CV_8U, cv::Scalar(255));
    cv::Mat bgra;
    if (c.size() <= 2) cv::merge(std::vector<cv::Mat>{c[0], c[0], c[0], c.size() == 2 ? c[1] : opaque}, bgra);
    else cv::merge(std::vector<cv::Mat>{c[0], c[1], c[2], c.size() == 4 ? c[3] : opaque}, bgra);
    return bgra;
}

// A material's texture of `type` as 8-bit BGRA, or an empty image if it names none. An embedded
// texture ("*0" in glTF/GLB, FBX) comes from the scene, any other path from beside the mesh file.
cv::Mat MaterialTexture(const aiScene* scene, const aiMaterial* material, aiTextureType type, const std::filesystem::path& mesh_path,
                        const std::string& where) {
    aiString name;
    if (material->GetTexture(type, 0, &name) != AI_SUCCESS) return {};
    cv::Mat image;
    if (const aiTexture* t = scene->GetEmbeddedTexture(name.C_Str())) {
        if (t->mHeight == 0) {  // compressed (PNG, JPEG): mWidth is the byte count
            image = cv::imdecode(cv::Mat(1, static_cast<int>(t->mWidth), CV_8UC1, t->pcData), cv::IMREAD_UNCHANGED);
        } else {  // raw aiTexel rows: b, g, r, a
            image = cv::Mat(static_cast<int>(t->mHeight), static_cast<int>(t->mWidth), CV_8UC4, t->pcData).clone();
        }
    } else {
        std::string relative = name.C_Str();
        std::replace(relative.begin(), relative.end(), '\\', '/');  // Windows exporters write backslashes
        const std::filesystem::path file = mesh_path.parent_path() / relative;
        if (std::filesystem::is_regular_file(file)) image = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
    }
    if (image.empty()) {
        ThrowBadInput(where + ": its texture '" + name.C_Str() + "' cannot be read; put the image beside the mesh (paths are relative to it) or remove it from the material");
    }
    return ToBgra(image);
}

// The diffuse texture of a material with its coverage as alpha: the diffuse map's own alpha, or
// an opacity map's (MTL map_d) where the material has one: its alpha if it has any, else its grey.
cv::Mat DiffuseTexture(const aiScene* scene, const aiMaterial* material, const std::filesystem::path& mesh_path, const std::string& where) {
    cv::Mat bgra = MaterialTexture(scene, material, aiTextureType_DIFFUSE, mesh_path, where);
    if (bgra.empty()) return bgra;
    const cv::Mat opacity = MaterialTexture(scene, material, aiTextureType_OPACITY, mesh_path, where);
    if (!opacity.empty()) {
        if (opacity.size() != bgra.size()) {
            ThrowBadInput(where + ": its opacity map is " + std::to_string(opacity.cols) + "x" + std::to_string(opacity.rows) + " but its diffuse texture " +
                          std::to_string(bgra.cols) + "x" + std::to_string(bgra.rows) + "; give both the same size");
        }
        cv::Mat alpha;
        cv::extractChannel(opacity, alpha, 3);
        double lowest = 0;
        cv::minMaxLoc(alpha, &lowest);
        if (lowest == 255) cv::extractChannel(opacity, alpha, 0);
        cv::insertChannel(alpha, bgra, 3);
    }
    return bgra;
}

// Whether a texture has holes under Texture::Covers (alpha < 128 somewhere).
bool HasHoles(const cv::Mat& bgra) {
    cv::Mat alpha;
    cv::extractChannel(bgra, alpha, 3);
    return cv::countNonZero(alpha < 128) > 0;
}

std::shared_ptr<const Texture> ToTexture(const cv::Mat& bgra) {
    auto t = std::make_shared<Texture>();
    t->width = bgra.cols;
    t->height = bgra.rows;
    t->rgba.resize(4 * bgra.total());
    cv::Mat rgba(bgra.rows, bgra.cols, CV_8UC4, t->rgba.data());
    const int from_to[] = {0, 2, 1, 1, 2, 0, 3, 3};
    cv::mixChannels(&bgra, 1, &rgba, 1, from_to, 4);
    return t;
}

// Nearest texel at (u, v) as Texture::Texel picks it, in linear RGB.
Eigen::Vector3f SampleTexture(const cv::Mat& bgra, float u, float v) {
    const Texture shape{bgra.cols, bgra.rows, {}};
    const int texel = static_cast<int>(shape.Texel(u, v) / 4);
    const cv::Vec4b c = bgra.at<cv::Vec4b>(texel / bgra.cols, texel % bgra.cols);
    return Linear(c[2] / 255.0f, c[1] / 255.0f, c[0] / 255.0f);
}

// Origins of the empty nodes named `name`, in the file's root frame.
void FindEmptyNodes(const aiNode* node, const aiMatrix4x4& parent, const char* name, std::vector<Eigen::Vector3f>& found) {
    const aiMatrix4x4 global = parent * node->mTransformation;
    if (node->mNumMeshes == 0 && std::string_view(node->mName.C_Str()) == name) found.emplace_back(global.a4, global.b4, global.c4);
    for (unsigned i = 0; i < node->mNumChildren; ++i) FindEmptyNodes(node->mChildren[i], global, name, found);
}

std::optional<Eigen::Vector3f> AxisNode(const aiScene* scene, const char* name, const std::string& where) {
    std::vector<Eigen::Vector3f> found;
    FindEmptyNodes(scene->mRootNode, aiMatrix4x4(), name, found);
    if (found.size() > 1) ThrowBadInput(where + ": has " + std::to_string(found.size()) + " empty nodes named '" + name + "'; keep one");
    if (found.empty()) return std::nullopt;
    if (!found[0].allFinite()) ThrowBadInput(where + ": the '" + name + "' node's position is not finite; repair the file");
    return found[0];
}

// Sizes in bytes of PLY's scalar types; 0 for a name that is none.
size_t PlyTypeSize(const std::string& type) {
    if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
    if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
    if (type == "int" || type == "uint" || type == "int32" || type == "uint32" || type == "float" || type == "float32") return 4;
    if (type == "double" || type == "float64") return 8;
    return 0;
}

struct PlyProperty {
    size_t size = 0;        // of the value, or of each list item
    size_t count_size = 0;  // of a list's length; 0 for a scalar
};

struct PlyElement {
    std::string name;
    uint64_t count = 0;
    std::vector<PlyProperty> properties;
};

// What assimp 5.2's PLY reader cannot survive is refused before it sees the file (tools/fuzz
// found most of it): a header without end_header, a stray header line or a property of unknown
// type (endless loops or a failed internal check), no vertex element, and data shorter than the
// header's elements, binary (read past the file's end) or ASCII (endless loop). Colours per face
// are refused too: assimp drops them and the mesh would render white. The file is read whole
// here and again by assimp; meshes are loaded once per run, so the second read was left.
void CheckPly(const std::filesystem::path& path, const std::string& where) {
    std::ifstream in(path, std::ios::binary);
    const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t header_end = file.find("\nend_header");
    if (file.rfind("ply", 0) != 0 || header_end == std::string::npos) {
        ThrowBadInput(where + ": is not a PLY file (no 'ply' line first or no 'end_header' line); re-export it");
    }
    const auto bad = [&](const std::string& what) { ThrowBadInput(where + ": " + what + "; re-export it"); };
    std::istringstream header(file.substr(0, header_end));
    std::string line, format;
    std::vector<PlyElement> elements;
    while (std::getline(header, line)) {
        std::istringstream words(line);
        std::string keyword;
        words >> keyword;
        if (keyword != "ply" && keyword != "format" && keyword != "comment" && keyword != "obj_info" && keyword != "element" && keyword != "property" && !keyword.empty()) {
            bad("has a header line PLY does not know ('" + line.substr(0, 40) + "'); a header holds only format, comment, obj_info, element and property lines");
        }
        if (keyword == "format") words >> format;
        if (keyword == "element") {
            PlyElement e;
            if (!(words >> e.name >> e.count)) bad("has a malformed element line '" + line + "'");
            elements.push_back(e);
        }
        if (keyword != "property") continue;
        if (elements.empty()) bad("has a property before any element");
        std::string type, item, name;
        words >> type;
        PlyProperty p;
        const bool list = type == "list";
        if (list) {
            words >> type >> item >> name;
            p.count_size = PlyTypeSize(type);
            p.size = PlyTypeSize(item);
        } else {
            words >> name;
            p.size = PlyTypeSize(type);
        }
        // A type name assimp does not know sends it into an endless loop in an ASCII file and
        // fails one of its checks in a binary one (tools/fuzz found both).
        if (p.size == 0 || (list && p.count_size == 0)) bad("has a property of unknown type ('" + line + "'); PLY's types are char, uchar, short, ushort, int, uint, float, double and their int8...float64 names");
        if (elements.back().name == "face" && (name == "red" || name == "green" || name == "blue" || name == "diffuse_red")) {
            ThrowBadInput(where + ": has colours per face, which berrysynth cannot read; move them to the vertices (MeshLab: Filters > Color Creation and Processing > Transfer Color: Face to Vertex)");
        }
        elements.back().properties.push_back(p);
    }
    // assimp reads more header after an end_header line that holds more ("end_headermd5version"),
    // and past the file's end (tools/fuzz).
    size_t at = header_end + std::string_view("\nend_header").size();
    if (file.compare(at, 2, "\r\n") == 0) at += 2;
    else if (file.compare(at, 1, "\n") == 0) at += 1;
    else bad("has more than 'end_header' on its end_header line");
    // A binary PLY without vertices sends assimp 5.2 past the end of the file too (tools/fuzz).
    if (std::none_of(elements.begin(), elements.end(), [](const PlyElement& e) { return e.name == "vertex" && e.count > 0; })) {
        bad("declares no vertices (no 'element vertex N' line with N > 0)");
    }
    // ASCII is parsed with checks; assimp takes a mangled format word ("binary_little\x1fendian")
    // for binary, so anything else is walked, little-endian if it says so.
    if (format.rfind("ascii", 0) == 0) {
        // One line per element, a number per value, a list's length before its items.
        std::istringstream body(file.substr(at));
        for (const PlyElement& e : elements) {
            for (uint64_t k = 0; k < e.count; ++k) {
                do {
                    if (!std::getline(body, line)) bad("is truncated: its data ends before '" + e.name + "' element " + std::to_string(k) + " of the " + std::to_string(e.count) + " its header declares");
                } while (line.find_first_not_of(" \t\r") == std::string::npos && !e.properties.empty());
                std::istringstream values(line);
                for (const PlyProperty& p : e.properties) {
                    double n = 0;
                    if (!(values >> n) || (p.count_size && (n < 0 || n != std::floor(n)))) bad("has a malformed '" + e.name + "' element " + std::to_string(k) + " ('" + line.substr(0, 40) + "')");
                    for (double item, i = 0; p.count_size && i < n; ++i) {
                        if (!(values >> item)) bad("has a malformed '" + e.name + "' element " + std::to_string(k) + " ('" + line.substr(0, 40) + "')");
                    }
                }
            }
        }
        return;
    }
    const bool little = format.find("little") != std::string::npos;
    for (const PlyElement& e : elements) {
        size_t least = 0;  // bytes of one element with empty lists
        for (const PlyProperty& p : e.properties) least += p.count_size ? p.count_size : p.size;
        if (least == 0) continue;
        if (e.count > (file.size() - at) / least) {
            bad("is truncated: its binary data ends before the " + std::to_string(e.count) + " '" + e.name + "' elements its header declares");
        }
        const auto truncated = [&](uint64_t k) {
            bad("is truncated: its binary data ends inside '" + e.name + "' element " + std::to_string(k) + " of the " + std::to_string(e.count) + " its header declares");
        };
        for (uint64_t k = 0; k < e.count; ++k) {
            for (const PlyProperty& p : e.properties) {
                if (p.count_size == 0) {
                    if (p.size > file.size() - at) truncated(k);
                    at += p.size;
                    continue;
                }
                if (p.count_size > file.size() - at) truncated(k);
                uint64_t n = 0;
                for (size_t b = 0; b < p.count_size; ++b) n = (n << 8) | static_cast<uint8_t>(file[at + (little ? p.count_size - 1 - b : b)]);
                at += p.count_size;
                if (n > (file.size() - at) / p.size) truncated(k);
                at += static_cast<size_t>(n) * p.size;
            }
        }
    }
}

}  // namespace
}  // namespace berrysynth::scene

// Debian builds assimp with ASSIMP_BUILD_DEBUG, so its internal checks (ai_assert) stay on and
// abort the process; malformed files reach them (a binary PLY with a mistyped property failed
// "numOut != pMesh->mNumFaces" in TriangulateProcess before CheckPly refused such files; other
// formats may still). libassimp exports this function and
// calls it through the PLT, so this definition replaces its own: the throw leaves the failed
// step, assimp returns no scene and LoadMesh reports the check as bad input.
namespace Assimp {
void aiAssertViolation(const char* expression, const char* file, int line) {
    berrysynth::scene::failed_assimp_check = std::string("'").append(expression) + "' failed at " + file + ":" + std::to_string(line);
    throw std::runtime_error(berrysynth::scene::failed_assimp_check);
}
}  // namespace Assimp

namespace berrysynth::scene {

MeshFile LoadMesh(const std::filesystem::path& path, const FileLoc& named_at) {
    const std::string where = named_at.ToString() + ": mesh '" + path.string() + "'";
    // assimp reads a file that starts with PLY's magic as PLY whatever its extension, when the
    // extension's reader refuses it (tools/fuzz: a .glb holding a PLY without end_header hung).
    char magic[3] = {};
    std::ifstream(path, std::ios::binary).read(magic, sizeof magic);
    if (path.extension() == ".ply" || path.extension() == ".PLY" || std::string_view(magic, sizeof magic) == "ply") CheckPly(path, where);
    Assimp::Importer importer;
    // PreTransformVertices flattens the node hierarchy with its transforms; points and lines
    // are dropped by SortByPType + the ignore flags.
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    // COLLADA nodes are named by their name attribute (what modelling tools show), not their id.
    importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_USE_COLLADA_NAMES, true);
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
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".dae") {
        // assimp turns every COLLADA file Y-up (Z_UP: (x, y, z) -> (x, z, -y)) in the root node;
        // a turn of +90 degrees about X undoes that for Z_UP and makes Y_UP files Z-up, as Gazebo
        // does. The importer lets its scene be edited before post-processing.
        const aiMatrix4x4 y_up_to_z_up(1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1);
        aiNode* root = const_cast<aiScene*>(scene)->mRootNode;
        root->mTransformation = y_up_to_z_up * root->mTransformation;
    }
    MeshFile out;
    // Before PreTransformVertices, which removes the node hierarchy.
    out.stem = AxisNode(scene, "stem", where);
    out.tip = AxisNode(scene, "tip", where);
    if (out.stem.has_value() != out.tip.has_value()) {
        ThrowBadInput(where + ": has an empty node named '" + (out.stem ? "stem" : "tip") + "' but none named '" + (out.stem ? "tip" : "stem") +
                      "'; a fruit axis needs both (or give stem and tip in the spec)");
    }
    if (out.stem && (*out.tip - *out.stem).norm() <= 1e-6f * std::max(1.0f, out.stem->norm())) {
        ThrowBadInput(where + ": its 'stem' and 'tip' nodes coincide; they define the fruit's axis");
    }
    scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                         aiProcess_PreTransformVertices | aiProcess_SortByPType |
                                         aiProcess_GenSmoothNormals | aiProcess_FindInvalidData);
    if (scene == nullptr) ThrowBadInput(unreadable());
    const bool gltf = ext == ".gltf" || ext == ".glb";
    std::map<unsigned, cv::Mat> textures;  // by material index
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* in = scene->mMeshes[m];
        if ((in->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) && in->HasTextureCoords(0) && in->mMaterialIndex < scene->mNumMaterials &&
            !textures.contains(in->mMaterialIndex)) {
            textures[in->mMaterialIndex] = DiffuseTexture(scene, scene->mMaterials[in->mMaterialIndex], path, where);
        }
    }
    // A texture with holes is kept on the mesh (Mesh::texture) when all of the file's triangles
    // use its material, as a leaf card's do; glTF's alphaMode OPAQUE (its default) ignores alpha.
    // Anything else is baked into the vertex colours at the vertices, opaque: a Mesh has one
    // texture, and baking costs the renderer nothing.
    std::shared_ptr<const Texture> alpha_texture;
    {
        std::optional<unsigned> only;
        bool one = true;
        for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
            const aiMesh* in = scene->mMeshes[m];
            if (!(in->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
            one = one && in->HasTextureCoords(0) && (!only || *only == in->mMaterialIndex);
            only = in->mMaterialIndex;
        }
        if (one && only && textures.contains(*only) && !textures[*only].empty() && HasHoles(textures[*only])) {
            aiString mode("OPAQUE");
            if (gltf) scene->mMaterials[*only]->Get(AI_MATKEY_GLTF_ALPHAMODE, mode);
            if (!gltf || std::string_view(mode.C_Str()) != "OPAQUE") alpha_texture = ToTexture(textures[*only]);
        }
    }
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* in = scene->mMeshes[m];
        if (!(in->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
        Mesh part;
        const Eigen::Vector3f fallback = MaterialColor(scene, in, gltf);
        const cv::Mat* texture = nullptr;  // to bake
        if (!alpha_texture && textures.contains(in->mMaterialIndex) && !textures[in->mMaterialIndex].empty()) texture = &textures[in->mMaterialIndex];
        for (unsigned i = 0; i < in->mNumVertices; ++i) {
            const aiVector3D& v = in->mVertices[i];
            // The file's node transforms can still overflow finite vertices.
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
                ThrowBadInput(where + ": vertex " + std::to_string(i) + " is not finite after the file's node transforms; repair the mesh");
            }
            part.positions.emplace_back(v.x, v.y, v.z);
            part.normals.push_back(in->HasNormals() ? Eigen::Vector3f(in->mNormals[i].x, in->mNormals[i].y, in->mNormals[i].z) : Eigen::Vector3f::UnitZ());
            Eigen::Vector3f color = in->HasVertexColors(0) ? FileColor(in->mColors[0][i].r, in->mColors[0][i].g, in->mColors[0][i].b, gltf) : fallback;
            if (in->HasTextureCoords(0)) {
                part.uvs.emplace_back(in->mTextureCoords[0][i].x, in->mTextureCoords[0][i].y);
                // The MTL and glTF rule: the texture multiplies the diffuse colour.
                if (texture != nullptr) color = color.cwiseProduct(SampleTexture(*texture, part.uvs.back().x(), part.uvs.back().y()));
            }
            part.colors.push_back(color);
        }
        for (unsigned f = 0; f < in->mNumFaces; ++f) {
            const aiFace& face = in->mFaces[f];
            if (face.mNumIndices != 3) continue;
            part.triangles.emplace_back(face.mIndices[0], face.mIndices[1], face.mIndices[2]);
        }
        out.mesh.Append(part);
    }
    out.mesh.texture = alpha_texture;
    if (out.mesh.triangles.empty()) ThrowBadInput(where + ": has no triangles; export the surface, not just points or lines");
    double area = 0;
    for (const Eigen::Vector3i& t : out.mesh.triangles) {
        const std::vector<Eigen::Vector3f>& x = out.mesh.positions;
        area += (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]).norm();
    }
    if (!(area > 0)) ThrowBadInput(where + ": all triangles have zero area; re-export the surface with its real vertex positions");
    return out;
}

}  // namespace berrysynth::scene
