#include "scene/mesh.h"

#include <Eigen/Geometry>

#include "scene/error.h"

namespace berrysynth::scene {

void Mesh::Append(const Mesh& other) {
    const int offset = static_cast<int>(positions.size());
    positions.insert(positions.end(), other.positions.begin(), other.positions.end());
    normals.insert(normals.end(), other.normals.begin(), other.normals.end());
    colors.insert(colors.end(), other.colors.begin(), other.colors.end());
    if (!uvs.empty() || !other.uvs.empty()) {
        uvs.resize(positions.size() - other.positions.size(), Eigen::Vector2f::Zero());
        if (other.uvs.empty()) {
            uvs.resize(positions.size(), Eigen::Vector2f::Zero());
        } else {
            uvs.insert(uvs.end(), other.uvs.begin(), other.uvs.end());
        }
    }
    for (const Eigen::Vector3i& t : other.triangles) {
        triangles.push_back(t + Eigen::Vector3i::Constant(offset));
    }
}

Bounds ComputeBounds(const Mesh& mesh) {
    BERRYSYNTH_CHECK(!mesh.positions.empty());
    Bounds b{mesh.positions[0], mesh.positions[0]};
    for (const Eigen::Vector3f& p : mesh.positions) {
        b.min = b.min.cwiseMin(p);
        b.max = b.max.cwiseMax(p);
    }
    return b;
}

void ComputeVertexNormals(Mesh& mesh) {
    mesh.normals.assign(mesh.positions.size(), Eigen::Vector3f::Zero());
    for (const Eigen::Vector3i& t : mesh.triangles) {
        const Eigen::Vector3f& a = mesh.positions[t[0]];
        const Eigen::Vector3f n = (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a);
        for (int k = 0; k < 3; ++k) mesh.normals[t[k]] += n;
    }
    for (Eigen::Vector3f& n : mesh.normals) {
        const float len = n.norm();
        n = len > 0 ? Eigen::Vector3f(n / len) : Eigen::Vector3f::UnitZ();
    }
}

}  // namespace berrysynth::scene
