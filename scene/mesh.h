// A triangle mesh with per-vertex attributes, as every layer sees it after loading.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace berrysynth::scene {

// Surface appearance shared by a whole mesh. Colours are linear RGB in [0, 1].
struct Material {
    float roughness = 0.5f;  // GGX roughness (alpha = roughness^2): glossy berry skin ~0.3
    float specular = 0.04f;  // reflectance at normal incidence
};

struct Mesh {
    std::vector<Eigen::Vector3f> positions;  // metres, model coordinates
    std::vector<Eigen::Vector3f> normals;    // unit, outward; same size as positions
    std::vector<Eigen::Vector3f> colors;     // linear RGB per vertex; same size as positions
    std::vector<Eigen::Vector2f> uvs;        // optional: empty or same size as positions
    std::vector<Eigen::Vector3i> triangles;  // counter-clockwise seen from outside
    Material material;

    size_t TriangleCount() const { return triangles.size(); }
    void Append(const Mesh& other);  // keeps this mesh's material
};

// Axis-aligned bounds of the positions; the mesh must not be empty.
struct Bounds {
    Eigen::Vector3f min;
    Eigen::Vector3f max;
    Eigen::Vector3f Centre() const { return 0.5f * (min + max); }
    Eigen::Vector3f Size() const { return max - min; }
};
Bounds ComputeBounds(const Mesh& mesh);

// True when every connected part of the mesh is a closed shell wound outward: each directed edge
// occurs once and its reverse once, and each part encloses a positive volume. From outside such
// a mesh only its front faces can be seen, so a renderer may cull the back ones.
bool IsClosedOutward(const Mesh& mesh);

// Replaces normals by area-weighted vertex normals of the triangles.
void ComputeVertexNormals(Mesh& mesh);

}  // namespace berrysynth::scene
