#include "scene/mesh_loader.h"

#include "scene/color.h"

#include <assimp/GltfMaterial.h>
#include <assimp/ObjMaterial.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string_view>
#include <tuple>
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

// A texture image named `name` as 8-bit BGRA. An embedded texture ("*0" in glTF/GLB, FBX) comes
// from the scene, any other path from beside the mesh file.
cv::Mat ReadTexture(const aiScene* scene, const std::string& name, const std::filesystem::path& mesh_path, const std::string& where) {
    cv::Mat image;
    if (const aiTexture* t = scene->GetEmbeddedTexture(name.c_str())) {
        if (t->mHeight == 0) {  // compressed (PNG, JPEG): mWidth is the byte count
            image = cv::imdecode(cv::Mat(1, static_cast<int>(t->mWidth), CV_8UC1, t->pcData), cv::IMREAD_UNCHANGED);
        } else {  // raw aiTexel rows: b, g, r, a
            image = cv::Mat(static_cast<int>(t->mHeight), static_cast<int>(t->mWidth), CV_8UC4, t->pcData).clone();
        }
    } else {
        std::string relative = name;
        std::replace(relative.begin(), relative.end(), '\\', '/');  // Windows exporters write backslashes
        const std::filesystem::path file = mesh_path.parent_path() / relative;
        if (std::filesystem::is_regular_file(file)) image = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
    }
    if (image.empty()) {
        ThrowBadInput(where + ": its texture '" + name + "' cannot be read; put the image beside the mesh (paths are relative to it) or remove it from the material");
    }
    return ToBgra(image);
}

// A material's texture of `type` as 8-bit BGRA, or an empty image if it names none.
cv::Mat MaterialTexture(const aiScene* scene, const aiMaterial* material, aiTextureType type, const std::filesystem::path& mesh_path,
                        const std::string& where) {
    aiString name;
    if (material->GetTexture(type, 0, &name) != AI_SUCCESS) return {};
    return ReadTexture(scene, name.C_Str(), mesh_path, where);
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

// A material's normal map as 8-bit BGRA (tangent space, OpenGL's +v green), or an empty image:
// glTF's normalTexture or MTL norm (assimp's NORMALS); else MTL bump / map_Bump (its HEIGHT),
// which Blender writes for a normal map too: a coloured image is one, a grey image is heights
// h (0..1, the grey), turned into the normals of a surface that rises bm (the MTL's -bm, 1
// without) times h's step per texel across one texel, by central differences.
cv::Mat NormalTexture(const aiScene* scene, const aiMaterial* material, const std::filesystem::path& mesh_path, const std::string& where) {
    cv::Mat normals = MaterialTexture(scene, material, aiTextureType_NORMALS, mesh_path, where);
    if (!normals.empty()) return normals;
    cv::Mat bump = MaterialTexture(scene, material, aiTextureType_HEIGHT, mesh_path, where);
    if (bump.empty()) return bump;
    std::vector<cv::Mat> c;
    cv::split(bump, c);
    if (cv::norm(c[0], c[1], cv::NORM_INF) > 2 || cv::norm(c[1], c[2], cv::NORM_INF) > 2) return bump;
    float bm = 1;
    material->Get(AI_MATKEY_OBJ_BUMPMULT_HEIGHT(0), bm);
    const cv::Mat& h = c[1];
    const auto at = [&](int y, int x) { return h.at<uint8_t>((y + h.rows) % h.rows, (x + h.cols) % h.cols) / 255.0f; };  // repeating
    for (int y = 0; y < h.rows; ++y) {
        for (int x = 0; x < h.cols; ++x) {
            // Rows run down the image, v up it.
            const Eigen::Vector3f n = Eigen::Vector3f(-bm * (at(y, x + 1) - at(y, x - 1)) / 2, bm * (at(y + 1, x) - at(y - 1, x)) / 2, 1).normalized();
            const auto byte = [](float t) { return static_cast<uint8_t>(std::lround(127.5f * (t + 1))); };
            bump.at<cv::Vec4b>(y, x) = cv::Vec4b(byte(n.z()), byte(n.y()), byte(n.x()), 255);
        }
    }
    return bump;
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

// Whether the file's text holds `text`.
bool FileHolds(const std::filesystem::path& path, std::string_view text) {
    std::ifstream in(path, std::ios::binary);
    const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return file.find(text) != std::string::npos;
}

// The GGX roughness and reflectance at normal incidence that a material gives, where it gives
// them. glTF's metallic-roughness: the roughness factor as it is; a metal reflects its base
// colour and has no diffuse part, so specular = 0.04 + metallic * (mean base colour factor -
// 0.04), one number where a metal would tint its highlight (the metallicRoughness texture is not
// read). A Phong exponent n (MTL Ns, COLLADA <shininess>) through the Beckmann match of Walter et
// al. 2007, alpha^2 = 2 / (n + 2), and alpha = roughness^2: Ns 10 -> 0.64, 100 -> 0.38,
// 1000 -> 0.21. assimp reports shininess 0 for an MTL material without Ns and 10 for a COLLADA
// effect without <shininess>, so an exponent of 0 counts as none and a COLLADA file's only when
// its text holds the element (`phong`). Phong's specular colour (Ks) is no reflectance and is
// not read; other formats give neither.
struct Surface {
    std::optional<float> roughness, specular;
};
Surface FileSurface(const aiMaterial* material, bool gltf, bool phong) {
    Surface s;
    if (gltf) {
        float roughness = 1, metallic = 1;  // glTF's defaults
        aiColor4D base(1, 1, 1, 1);
        material->Get(AI_MATKEY_ROUGHNESS_FACTOR, roughness);
        material->Get(AI_MATKEY_METALLIC_FACTOR, metallic);
        material->Get(AI_MATKEY_BASE_COLOR, base);
        metallic = std::clamp(metallic, 0.0f, 1.0f);
        s.roughness = std::clamp(roughness, 0.0f, 1.0f);
        s.specular = std::clamp(0.04f + metallic * ((base.r + base.g + base.b) / 3 - 0.04f), 0.0f, 1.0f);
        return s;
    }
    float exponent = 0;
    if (phong && material->Get(AI_MATKEY_SHININESS, exponent) == AI_SUCCESS && exponent > 0) {
        s.roughness = std::pow(2 / (exponent + 2), 0.25f);
    }
    return s;
}

// One textured material's maps, of one size.
struct Tile {
    cv::Mat bgra;     // diffuse colour (sRGB) and coverage; white where the material has only a normal map
    cv::Mat normals;  // BGRA, NormalTexture's; or empty
};

// A piece of the file that one material covers: its vertices and, where `tile` >= 0, the
// tile whose texels multiply its colours through its UVs.
struct Part {
    Mesh mesh;
    int tile = -1;
};

// Texels a side of the white tile where an atlas's untextured parts look.
constexpr int kWhiteTile = 4;
// Texels of a tile's edge repeated around it in an atlas, so that filtering and the first
// mipmap levels do not reach into its neighbours.
constexpr int kGutter = 4;
// llvmpipe's largest 2D texture.
constexpr int kMaxAtlasTexels = 16384;

// The mesh of the file's parts with one texture (Mesh::texture) that every triangle samples
// through its UVs: the only tile as it is (its UVs may repeat it), or an atlas of the tiles, each
// with a gutter, and a white tile for the untextured parts, the UVs moved into each part's tile.
// An atlas cannot repeat a tile, so a part whose UVs leave [0, 1] is sampled at its vertices
// into its colours instead (as every texture was before per-pixel textures) and looks at white.
Mesh Assemble(std::vector<Part> parts, const std::vector<Tile>& tiles, const std::string& where) {
    Mesh out;
    std::set<int> used;
    bool untextured = false;
    for (const Part& p : parts) {
        if (p.tile >= 0) used.insert(p.tile);
        else untextured = true;
    }
    if (used.empty() || (used.size() == 1 && !untextured)) {
        for (const Part& p : parts) out.Append(p.mesh);
        if (used.empty()) return out;
        const Tile& tile = tiles[*used.begin()];
        out.texture = ToTexture(tile.bgra);
        if (!tile.normals.empty()) out.normal_map = ToTexture(tile.normals);
        return out;
    }
    for (Part& p : parts) {
        if (p.tile < 0) continue;
        const bool inside = std::all_of(p.mesh.uvs.begin(), p.mesh.uvs.end(), [](const Eigen::Vector2f& uv) {
            return uv.minCoeff() >= -1e-4f && uv.maxCoeff() <= 1 + 1e-4f;
        });
        if (inside) continue;
        for (size_t i = 0; i < p.mesh.colors.size(); ++i) {
            p.mesh.colors[i] = p.mesh.colors[i].cwiseProduct(SampleTexture(tiles[p.tile].bgra, p.mesh.uvs[i].x(), p.mesh.uvs[i].y()));
        }
        p.tile = -1;
    }
    // The atlas's images: the tiles, then white; in shelves, the tallest first. The normal maps'
    // atlas has the same layout, flat where a tile has none.
    std::vector<cv::Mat> images, normals;
    const cv::Scalar flat(255, 128, 128, 255);  // BGRA of (0, 0, 1)
    for (const Tile& t : tiles) {
        images.push_back(t.bgra);
        normals.push_back(t.normals.empty() ? cv::Mat(t.bgra.size(), CV_8UC4, flat) : t.normals);
    }
    images.emplace_back(kWhiteTile, kWhiteTile, CV_8UC4, cv::Scalar::all(255));
    normals.emplace_back(kWhiteTile, kWhiteTile, CV_8UC4, flat);
    const bool has_normals = std::any_of(used.begin(), used.end(), [&](int i) { return !tiles[i].normals.empty(); });
    const int white = static_cast<int>(tiles.size());
    std::vector<int> order;
    double area = 0;
    int widest = 0;
    for (int i = 0; i < static_cast<int>(images.size()); ++i) {
        if (i != white && !used.contains(i)) continue;
        order.push_back(i);
        area += double(images[i].cols + 2 * kGutter) * (images[i].rows + 2 * kGutter);
        widest = std::max(widest, images[i].cols + 2 * kGutter);
    }
    std::sort(order.begin(), order.end(), [&](int a, int b) { return images[a].rows > images[b].rows; });
    const int width = std::max(widest, static_cast<int>(std::ceil(std::sqrt(area))));
    std::vector<cv::Rect> placed(images.size());
    int x = 0, y = 0, shelf = 0;
    for (const int i : order) {
        const cv::Size size(images[i].cols + 2 * kGutter, images[i].rows + 2 * kGutter);
        if (x + size.width > width) {
            x = 0;
            y += shelf;
            shelf = 0;
        }
        placed[i] = cv::Rect(x + kGutter, y + kGutter, images[i].cols, images[i].rows);
        x += size.width;
        shelf = std::max(shelf, size.height);
    }
    const int height = y + shelf;
    if (width > kMaxAtlasTexels || height > kMaxAtlasTexels) {
        ThrowBadInput(where + ": its " + std::to_string(used.size()) + " textures need an atlas of " + std::to_string(width) + "x" + std::to_string(height) +
                      " texels, more than the renderer's " + std::to_string(kMaxAtlasTexels) + "; scale the textures down or merge them");
    }
    cv::Mat atlas(height, width, CV_8UC4, cv::Scalar::all(0)), normal_atlas(height, width, CV_8UC4, flat);
    for (const int i : order) {
        const cv::Rect& r = placed[i];
        const cv::Rect framed(r.x - kGutter, r.y - kGutter, r.width + 2 * kGutter, r.height + 2 * kGutter);
        cv::Mat into = atlas(framed), normals_into = normal_atlas(framed);
        cv::copyMakeBorder(images[i], into, kGutter, kGutter, kGutter, kGutter, cv::BORDER_REPLICATE);
        if (has_normals) cv::copyMakeBorder(normals[i], normals_into, kGutter, kGutter, kGutter, kGutter, cv::BORDER_REPLICATE);
    }
    for (Part& p : parts) {
        const cv::Rect& r = placed[p.tile >= 0 ? p.tile : white];
        if (p.tile < 0) p.mesh.uvs.assign(p.mesh.positions.size(), Eigen::Vector2f(0.5f, 0.5f));
        for (Eigen::Vector2f& uv : p.mesh.uvs) {
            // v = 0 is a tile's bottom row, atlas row r.y + r.height.
            uv = Eigen::Vector2f((r.x + uv.x() * r.width) / width, 1.0f - (r.y + (1.0f - uv.y()) * r.height) / height);
        }
        out.Append(p.mesh);
    }
    out.texture = ToTexture(atlas);
    if (has_normals) out.normal_map = ToTexture(normal_atlas);
    return out;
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
    std::string name;
    std::string type;       // of the value, or of each list item
    size_t size = 0;        // of the value, or of each list item
    size_t count_size = 0;  // of a list's length; 0 for a scalar
    // Filled by ReadPly when asked: every element's value, or its list's items one after another
    // (element k's items are values[offsets[k]] .. values[offsets[k + 1] - 1]).
    std::vector<double> values;
    std::vector<size_t> offsets;
};

struct PlyElement {
    std::string name;
    uint64_t count = 0;
    std::vector<PlyProperty> properties;
    // The first property of one of these names that is a list (`list`) or a number.
    const PlyProperty* Find(std::initializer_list<std::string_view> names, bool list = false) const {
        for (const PlyProperty& p : properties) {
            if (std::find(names.begin(), names.end(), p.name) != names.end() && (p.count_size != 0) == list) return &p;
        }
        return nullptr;
    }
};

struct PlyFile {
    std::vector<PlyElement> elements;
    std::vector<std::string> texture_files;  // "comment TextureFile NAME" lines (MeshLab, VCG), in order
    const PlyElement* Find(std::string_view name) const {
        for (const PlyElement& e : elements) {
            if (e.name == name) return &e;
        }
        return nullptr;
    }
};

// The value of a binary PLY scalar of `type` at `at`.
double PlyBinaryValue(const char* at, const std::string& type, bool little) {
    unsigned char b[8];
    const size_t n = PlyTypeSize(type);
    for (size_t i = 0; i < n; ++i) b[i] = static_cast<unsigned char>(at[little ? i : n - 1 - i]);  // little-endian in b
    const auto get = [&](auto v) {
        std::memcpy(&v, b, sizeof v);
        return static_cast<double>(v);
    };
    if (type == "char" || type == "int8") return get(int8_t{});
    if (type == "uchar" || type == "uint8") return get(uint8_t{});
    if (type == "short" || type == "int16") return get(int16_t{});
    if (type == "ushort" || type == "uint16") return get(uint16_t{});
    if (type == "int" || type == "int32") return get(int32_t{});
    if (type == "uint" || type == "uint32") return get(uint32_t{});
    if (type == "float" || type == "float32") return get(float{});
    return get(double{});
}

// What assimp 5.2's PLY reader cannot survive is refused before it sees the file (tools/fuzz
// found most of it): a header without end_header, a stray header line or a property of unknown
// type (endless loops or a failed internal check), no vertex element, and data shorter than the
// header's elements, binary (read past the file's end) or ASCII (endless loop). With
// `keep_values` the walk keeps every value (PlyProperty::values). The file is read whole here and
// again by assimp; meshes are loaded once per run, so the second read was left.
PlyFile ReadPly(const std::filesystem::path& path, const std::string& where, bool keep_values) {
    std::ifstream in(path, std::ios::binary);
    const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t header_end = file.find("\nend_header");
    if (file.rfind("ply", 0) != 0 || header_end == std::string::npos) {
        ThrowBadInput(where + ": is not a PLY file (no 'ply' line first or no 'end_header' line); re-export it");
    }
    const auto bad = [&](const std::string& what) { ThrowBadInput(where + ": " + what + "; re-export it"); };
    std::istringstream header(file.substr(0, header_end));
    std::string line, format;
    PlyFile ply;
    std::vector<PlyElement>& elements = ply.elements;
    while (std::getline(header, line)) {
        std::istringstream words(line);
        std::string keyword;
        words >> keyword;
        if (keyword != "ply" && keyword != "format" && keyword != "comment" && keyword != "obj_info" && keyword != "element" && keyword != "property" && !keyword.empty()) {
            bad("has a header line PLY does not know ('" + line.substr(0, 40) + "'); a header holds only format, comment, obj_info, element and property lines");
        }
        if (keyword == "format") words >> format;
        if (keyword == "comment") {
            std::string what, name;
            if (words >> what && what == "TextureFile" && std::getline(words >> std::ws, name)) {
                while (!name.empty() && (name.back() == '\r' || name.back() == ' ')) name.pop_back();
                ply.texture_files.push_back(name);
            }
        }
        if (keyword == "element") {
            PlyElement e;
            if (!(words >> e.name >> e.count)) bad("has a malformed element line '" + line + "'");
            elements.push_back(e);
        }
        if (keyword != "property") continue;
        if (elements.empty()) bad("has a property before any element");
        std::string type;
        words >> type;
        PlyProperty p;
        const bool list = type == "list";
        if (list) {
            words >> type >> p.type >> p.name;
            p.count_size = PlyTypeSize(type);
            p.size = PlyTypeSize(p.type);
        } else {
            p.type = type;
            words >> p.name;
            p.size = PlyTypeSize(type);
        }
        // A type name assimp does not know sends it into an endless loop in an ASCII file and
        // fails one of its checks in a binary one (tools/fuzz found both).
        if (p.size == 0 || (list && p.count_size == 0)) bad("has a property of unknown type ('" + line + "'); PLY's types are char, uchar, short, ushort, int, uint, float, double and their int8...float64 names");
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
    const auto keep = [&](PlyProperty& p, double value) {
        if (keep_values) p.values.push_back(value);
    };
    const auto start_list = [&](PlyProperty& p) {
        if (keep_values) p.offsets.push_back(p.values.size());
    };
    // ASCII is parsed with checks; assimp takes a mangled format word ("binary_little\x1fendian")
    // for binary, so anything else is walked, little-endian if it says so.
    if (format.rfind("ascii", 0) == 0) {
        // One line per element, a number per value, a list's length before its items.
        std::istringstream body(file.substr(at));
        for (PlyElement& e : elements) {
            for (uint64_t k = 0; k < e.count; ++k) {
                do {
                    if (!std::getline(body, line)) bad("is truncated: its data ends before '" + e.name + "' element " + std::to_string(k) + " of the " + std::to_string(e.count) + " its header declares");
                } while (line.find_first_not_of(" \t\r") == std::string::npos && !e.properties.empty());
                std::istringstream values(line);
                for (PlyProperty& p : e.properties) {
                    double n = 0;
                    if (!(values >> n) || (p.count_size && (n < 0 || n != std::floor(n)))) bad("has a malformed '" + e.name + "' element " + std::to_string(k) + " ('" + line.substr(0, 40) + "')");
                    if (!p.count_size) {
                        keep(p, n);
                        continue;
                    }
                    start_list(p);
                    for (double item, i = 0; i < n; ++i) {
                        if (!(values >> item)) bad("has a malformed '" + e.name + "' element " + std::to_string(k) + " ('" + line.substr(0, 40) + "')");
                        keep(p, item);
                    }
                }
            }
        }
    } else {
        const bool little = format.find("little") != std::string::npos;
        for (PlyElement& e : elements) {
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
                for (PlyProperty& p : e.properties) {
                    if (p.count_size == 0) {
                        if (p.size > file.size() - at) truncated(k);
                        if (keep_values) keep(p, PlyBinaryValue(&file[at], p.type, little));
                        at += p.size;
                        continue;
                    }
                    if (p.count_size > file.size() - at) truncated(k);
                    uint64_t n = 0;
                    for (size_t b = 0; b < p.count_size; ++b) n = (n << 8) | static_cast<uint8_t>(file[at + (little ? p.count_size - 1 - b : b)]);
                    at += p.count_size;
                    if (n > (file.size() - at) / p.size) truncated(k);
                    start_list(p);
                    for (uint64_t i = 0; keep_values && i < n; ++i) keep(p, PlyBinaryValue(&file[at + i * p.size], p.type, little));
                    at += static_cast<size_t>(n) * p.size;
                }
            }
        }
    }
    for (PlyElement& e : elements) {
        for (PlyProperty& p : e.properties) {
            if (keep_values && p.count_size) p.offsets.push_back(p.values.size());
        }
    }
    return ply;
}

// The colour scale of a PLY property type: 8-bit colours are 0..255, 16-bit 0..65535, floats 0..1.
double PlyColorScale(const std::string& type) {
    const size_t size = PlyTypeSize(type);
    if (type == "float" || type == "float32" || type == "double" || type == "float64") return 1;
    return size == 1 ? 255 : size == 2 ? 65535 : 4294967295.0;
}

// Colour property names of PLY vertices and faces: red, green, blue (MeshLab, Blender, VCG), r, g,
// b and diffuse_red ... (older scanners).
const PlyProperty* PlyColor(const PlyElement& e, int channel) {
    switch (channel) {
        case 0: return e.Find({"red", "r", "diffuse_red"});
        case 1: return e.Find({"green", "g", "diffuse_green"});
        default: return e.Find({"blue", "b", "diffuse_blue"});
    }
}

bool HasPlyColors(const PlyElement& e) { return PlyColor(e, 0) && PlyColor(e, 1) && PlyColor(e, 2); }

// The sRGB-decoded colour of element k.
Eigen::Vector3f PlyColorOf(const PlyElement& e, uint64_t k) {
    float c[3];
    for (int i = 0; i < 3; ++i) c[i] = static_cast<float>(PlyColor(e, i)->values[k] / PlyColorScale(PlyColor(e, i)->type));
    return Linear(c[0], c[1], c[2]);
}

// Whether a PLY's faces hold what assimp 5.2 reads wrongly or drops, so that PlyCorners reads
// the file instead: texture coordinates per face corner (MeshLab's and VCG's "texcoord" list),
// which assimp reads into the vertices, each keeping the last of its faces' pairs (a seam of the
// texture smears), or colours per face where the vertices have none (assimp drops them).
bool NeedsPlyCorners(const PlyFile& ply) {
    const PlyElement* face = ply.Find("face");
    const PlyElement* vertex = ply.Find("vertex");
    return face && (face->Find({"texcoord"}, true) || (HasPlyColors(*face) && !HasPlyColors(*vertex)));
}

// A PLY that NeedsPlyCorners, read here: each face's corners get its texture coordinates (else
// the vertex's s, t) and its colour where the vertices have none (flat per face), a vertex split
// where its faces give it different ones. Its textures are the "comment TextureFile" lines, a
// face's picked by its "texnumber" (the first without one); positions, normals and vertex colours
// are read as assimp reads them (colours where both have some are the vertices'), polygons cut
// into fans.
std::vector<Part> PlyCorners(const PlyFile& ply, const aiScene* scene, const std::filesystem::path& path, const std::string& where, std::vector<Tile>& tiles) {
    const PlyElement& vertex = *ply.Find("vertex");
    const PlyElement& face = *ply.Find("face");
    const auto bad = [&](const std::string& what) { ThrowBadInput(where + ": " + what + "; re-export it"); };
    const PlyProperty* xyz[3] = {vertex.Find({"x"}), vertex.Find({"y"}), vertex.Find({"z"})};
    const PlyProperty* nxyz[3] = {vertex.Find({"nx"}), vertex.Find({"ny"}), vertex.Find({"nz"})};
    const PlyProperty* indices = face.Find({"vertex_indices", "vertex_index"}, true);
    const PlyProperty* texcoord = face.Find({"texcoord"}, true);
    const PlyProperty* st[2] = {vertex.Find({"s", "u", "texture_u", "texture_s"}), vertex.Find({"t", "v", "texture_v", "texture_t"})};
    const bool has_uvs = texcoord || (st[0] && st[1]);
    const bool face_colors = HasPlyColors(face) && !HasPlyColors(vertex);
    const PlyProperty* texnumber = face.Find({"texnumber"});
    if (!xyz[0] || !xyz[1] || !xyz[2] || !indices) bad("has no vertex x, y, z or no face vertex_indices list");
    Mesh shared;  // the file's vertices, for the normals assimp would compute
    const Eigen::Vector3f fallback = scene->mNumMeshes ? MaterialColor(scene, scene->mMeshes[0], false) : Linear(0.6f, 0.6f, 0.6f);
    for (uint64_t i = 0; i < vertex.count; ++i) {
        shared.positions.emplace_back(xyz[0]->values[i], xyz[1]->values[i], xyz[2]->values[i]);
        shared.normals.push_back(nxyz[0] && nxyz[1] && nxyz[2] ? Eigen::Vector3f(nxyz[0]->values[i], nxyz[1]->values[i], nxyz[2]->values[i]).normalized()
                                                             : Eigen::Vector3f::UnitZ());
        shared.colors.push_back(HasPlyColors(vertex) ? PlyColorOf(vertex, i) : fallback);
    }
    // A list item as an index below `n`, or -1 (checked as a double: casting a huge one is undefined).
    const auto index = [](double x, uint64_t n) { return x >= 0 && x < static_cast<double>(n) ? static_cast<int>(x) : -1; };
    for (uint64_t f = 0; f < face.count; ++f) {
        for (size_t k = indices->offsets[f]; k < indices->offsets[f + 1]; ++k) {
            if (index(indices->values[k], vertex.count) < 0) bad("face " + std::to_string(f) + " names a vertex it does not have");
        }
        for (size_t k = indices->offsets[f] + 2; k < indices->offsets[f + 1]; ++k) {
            shared.triangles.emplace_back(indices->values[indices->offsets[f]], indices->values[k - 1], indices->values[k]);
        }
    }
    if (!(nxyz[0] && nxyz[1] && nxyz[2])) ComputeVertexNormals(shared);
    tiles.clear();
    for (const std::string& name : ply.texture_files) tiles.push_back({ReadTexture(scene, name, path, where), {}});
    std::map<int, Part> parts;  // by tile
    // (tile, the face whose colour the corner has or -1, vertex, u, v) -> the part's vertex
    std::map<std::tuple<int, int64_t, int, float, float>, int> welded;
    for (uint64_t f = 0; f < face.count; ++f) {
        const size_t first = indices->offsets[f], corners = indices->offsets[f + 1] - first;
        if (texcoord && texcoord->offsets[f + 1] - texcoord->offsets[f] != 2 * corners) {
            bad("face " + std::to_string(f) + " has " + std::to_string(texcoord->offsets[f + 1] - texcoord->offsets[f]) + " texcoord values for its " +
                std::to_string(corners) + " corners (two each)");
        }
        const int tile = has_uvs ? index(texnumber ? texnumber->values[f] : 0, tiles.size()) : -1;
        Part& part = parts[tile];
        part.tile = tile;
        std::vector<int> corner(corners);
        for (size_t c = 0; c < corners; ++c) {
            const int v = static_cast<int>(indices->values[first + c]);
            Eigen::Vector2f uv = Eigen::Vector2f::Zero();
            if (texcoord) uv = Eigen::Vector2f(texcoord->values[texcoord->offsets[f] + 2 * c], texcoord->values[texcoord->offsets[f] + 2 * c + 1]);
            else if (has_uvs) uv = Eigen::Vector2f(st[0]->values[v], st[1]->values[v]);
            const auto [at, added] = welded.try_emplace({tile, face_colors ? static_cast<int64_t>(f) : -1, v, uv.x(), uv.y()}, static_cast<int>(part.mesh.positions.size()));
            if (added) {
                part.mesh.positions.push_back(shared.positions[v]);
                part.mesh.normals.push_back(shared.normals[v]);
                part.mesh.colors.push_back(face_colors ? PlyColorOf(face, f) : shared.colors[v]);
                if (has_uvs) part.mesh.uvs.push_back(uv);
            }
            corner[c] = at->second;
        }
        for (size_t c = 2; c < corners; ++c) part.mesh.triangles.emplace_back(corner[0], corner[c - 1], corner[c]);
    }
    std::vector<Part> out;
    for (auto& [tile, part] : parts) out.push_back(std::move(part));
    return out;
}

// Whether the node or a node below it holds faces (triangles or polygons, not points or lines).
bool HoldsSurface(const aiScene* scene, const aiNode* node) {
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
        if (scene->mMeshes[node->mMeshes[i]]->mPrimitiveTypes & (aiPrimitiveType_TRIANGLE | aiPrimitiveType_POLYGON)) return true;
    }
    for (unsigned i = 0; i < node->mNumChildren; ++i) {
        if (HoldsSurface(scene, node->mChildren[i])) return true;
    }
    return false;
}

// MeshNodes' parts: the root (its own meshes only) where it has meshes, then each child of the
// root that holds a surface.
std::vector<aiNode*> Parts(const aiScene* scene) {
    std::vector<aiNode*> parts;
    aiNode* root = scene->mRootNode;
    if (root->mNumMeshes > 0) parts.push_back(root);
    for (unsigned i = 0; i < root->mNumChildren; ++i) {
        if (HoldsSurface(scene, root->mChildren[i])) parts.push_back(root->mChildren[i]);
    }
    return parts;
}

// The node and those below it reference no meshes: PreTransformVertices then leaves theirs out.
void DropMeshes(aiNode* node) {
    node->mNumMeshes = 0;
    for (unsigned i = 0; i < node->mNumChildren; ++i) DropMeshes(node->mChildren[i]);
}

// Keeps only part `k` of Parts: the nodes of every other part reference no meshes.
void KeepPart(const aiScene* scene, size_t k) {
    aiNode* root = scene->mRootNode;
    aiNode* kept = Parts(scene)[k];
    if (kept != root) root->mNumMeshes = 0;
    for (unsigned i = 0; i < root->mNumChildren; ++i) {
        if (root->mChildren[i] != kept) DropMeshes(root->mChildren[i]);
    }
}

}  // namespace
}  // namespace berrysynth::scene

// Debian builds assimp with ASSIMP_BUILD_DEBUG, so its internal checks (ai_assert) stay on and
// abort the process; malformed files reach them (a binary PLY with a mistyped property failed
// "numOut != pMesh->mNumFaces" in TriangulateProcess before ReadPly refused such files; other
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

namespace {

std::string Extension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}

std::string Unreadable(const Assimp::Importer& importer, const std::string& where) {
    return where + (failed_assimp_check.empty() ? ": cannot be read: " + std::string(importer.GetErrorString())
                                                : ": assimp could not read this mesh (internal check " + failed_assimp_check + ")") +
           "; re-export it as OBJ, PLY, STL, DAE, glTF or FBX with triangle faces and finite vertex positions";
}

// The file read by assimp, checked, Z-up (COLLADA), before post-processing; null never.
const aiScene* ReadScene(Assimp::Importer& importer, const std::filesystem::path& path, const std::string& where, std::optional<PlyFile>& ply) {
    // assimp reads a file that starts with PLY's magic as PLY whatever its extension, when the
    // extension's reader refuses it (tools/fuzz: a .glb holding a PLY without end_header hung).
    char magic[3] = {};
    std::ifstream(path, std::ios::binary).read(magic, sizeof magic);
    if (path.extension() == ".ply" || path.extension() == ".PLY" || std::string_view(magic, sizeof magic) == "ply") {
        ply = ReadPly(path, where, false);
        if (NeedsPlyCorners(*ply)) ply = ReadPly(path, where, true);  // with the values PlyCorners reads
    }
    // PreTransformVertices flattens the node hierarchy with its transforms; points and lines
    // are dropped by SortByPType + the ignore flags.
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    // COLLADA nodes are named by their name attribute (what modelling tools show), not their id.
    importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_USE_COLLADA_NAMES, true);
    failed_assimp_check.clear();
    const aiScene* scene = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
    if (scene == nullptr) ThrowBadInput(Unreadable(importer, where));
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
    if (Extension(path) == ".dae") {
        // assimp turns every COLLADA file Y-up (Z_UP: (x, y, z) -> (x, z, -y)) in the root node;
        // a turn of +90 degrees about X undoes that for Z_UP and makes Y_UP files Z-up, as Gazebo
        // does. The importer lets its scene be edited before post-processing.
        const aiMatrix4x4 y_up_to_z_up(1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1);
        aiNode* root = const_cast<aiScene*>(scene)->mRootNode;
        root->mTransformation = y_up_to_z_up * root->mTransformation;
    }
    return scene;
}

std::string Where(const std::filesystem::path& path, const FileLoc& named_at) { return named_at.ToString() + ": mesh '" + path.string() + "'"; }

}  // namespace

std::vector<std::string> MeshNodes(const std::filesystem::path& path, const FileLoc& named_at) {
    const std::string where = Where(path, named_at);
    Assimp::Importer importer;
    std::optional<PlyFile> ply;
    const aiScene* scene = ReadScene(importer, path, where, ply);
    std::vector<std::string> names;
    for (const aiNode* node : Parts(scene)) {
        names.push_back(node->mName.length > 0 ? node->mName.C_Str() : "node" + std::to_string(names.size()));
    }
    if (names.empty()) ThrowBadInput(where + ": has no triangles; export the surface, not just points or lines");
    return names;
}

MeshFile LoadMesh(const std::filesystem::path& path, const FileLoc& named_at, int node) {
    const std::string where = Where(path, named_at);
    Assimp::Importer importer;
    std::optional<PlyFile> ply;
    const aiScene* scene = ReadScene(importer, path, where, ply);
    if (node >= 0) KeepPart(scene, static_cast<size_t>(node));
    const std::string ext = Extension(path);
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
    if (scene == nullptr) ThrowBadInput(Unreadable(importer, where));
    const bool gltf = ext == ".gltf" || ext == ".glb";
    // Each textured material's tile; glTF's alphaMode OPAQUE (its default) ignores alpha.
    std::vector<Tile> tiles;
    std::map<unsigned, int> tile_of;  // by material index, -1: untextured
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* in = scene->mMeshes[m];
        if (!(in->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || !in->HasTextureCoords(0) || in->mMaterialIndex >= scene->mNumMaterials ||
            tile_of.contains(in->mMaterialIndex)) {
            continue;
        }
        const aiMaterial* material = scene->mMaterials[in->mMaterialIndex];
        Tile tile{DiffuseTexture(scene, material, path, where), NormalTexture(scene, material, path, where)};
        if (tile.bgra.empty() && !tile.normals.empty()) tile.bgra = cv::Mat(tile.normals.size(), CV_8UC4, cv::Scalar::all(255));
        // A tile's maps share its texels (one atlas layout): a normal map of another size is resampled.
        if (!tile.normals.empty() && tile.normals.size() != tile.bgra.size()) cv::resize(tile.normals, tile.normals, tile.bgra.size(), 0, 0, cv::INTER_AREA);
        aiString mode("OPAQUE");
        if (gltf) material->Get(AI_MATKEY_GLTF_ALPHAMODE, mode);
        if (!tile.bgra.empty() && gltf && std::string_view(mode.C_Str()) == "OPAQUE") cv::insertChannel(cv::Mat(tile.bgra.size(), CV_8U, cv::Scalar(255)), tile.bgra, 3);
        tile_of[in->mMaterialIndex] = tile.bgra.empty() ? -1 : static_cast<int>(tiles.size());
        if (!tile.bgra.empty()) tiles.push_back(std::move(tile));
    }
    std::vector<Part> parts;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* in = scene->mMeshes[m];
        if (!(in->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
        if (node >= 0 && in->mNumFaces == 0) continue;  // another part's material, in case PreTransformVertices keeps it
        Part& part = parts.emplace_back();
        if (in->HasTextureCoords(0) && tile_of.contains(in->mMaterialIndex)) part.tile = tile_of[in->mMaterialIndex];
        // The MTL and glTF rule: the texture multiplies the diffuse colour.
        const Eigen::Vector3f fallback = MaterialColor(scene, in, gltf);
        for (unsigned i = 0; i < in->mNumVertices; ++i) {
            const aiVector3D& v = in->mVertices[i];
            // The file's node transforms can still overflow finite vertices.
            if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
                ThrowBadInput(where + ": vertex " + std::to_string(i) + " is not finite after the file's node transforms; repair the mesh");
            }
            part.mesh.positions.emplace_back(v.x, v.y, v.z);
            part.mesh.normals.push_back(in->HasNormals() ? Eigen::Vector3f(in->mNormals[i].x, in->mNormals[i].y, in->mNormals[i].z) : Eigen::Vector3f::UnitZ());
            part.mesh.colors.push_back(in->HasVertexColors(0) ? FileColor(in->mColors[0][i].r, in->mColors[0][i].g, in->mColors[0][i].b, gltf) : fallback);
            if (in->HasTextureCoords(0)) part.mesh.uvs.emplace_back(in->mTextureCoords[0][i].x, in->mTextureCoords[0][i].y);
        }
        for (unsigned f = 0; f < in->mNumFaces; ++f) {
            const aiFace& face = in->mFaces[f];
            if (face.mNumIndices != 3) continue;
            part.mesh.triangles.emplace_back(face.mIndices[0], face.mIndices[1], face.mIndices[2]);
        }
    }
    // A Mesh has one material: the one over most of the file's surface gives its roughness and
    // specular reflectance.
    std::map<unsigned, double> area_of;  // by material index
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* in = scene->mMeshes[m];
        for (unsigned f = 0; f < in->mNumFaces; ++f) {
            const aiFace& face = in->mFaces[f];
            if (face.mNumIndices != 3) continue;
            const aiVector3D a = in->mVertices[face.mIndices[0]], b = in->mVertices[face.mIndices[1]], c = in->mVertices[face.mIndices[2]];
            area_of[in->mMaterialIndex] += ((b - a) ^ (c - a)).Length();
        }
    }
    const auto widest = std::max_element(area_of.begin(), area_of.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    Surface surface;
    if (widest != area_of.end() && widest->first < scene->mNumMaterials) {
        const bool phong = ext == ".obj" || (ext == ".dae" && FileHolds(path, "<shininess"));
        surface = FileSurface(scene->mMaterials[widest->first], gltf, phong);
    }
    if (ply && NeedsPlyCorners(*ply)) parts = PlyCorners(*ply, scene, path, where, tiles);
    out.mesh = Assemble(std::move(parts), tiles, where);
    out.mesh.material.roughness = surface.roughness.value_or(out.mesh.material.roughness);
    out.mesh.material.specular = surface.specular.value_or(out.mesh.material.specular);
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
