// Which cells of space a mesh's surface passes through: the placement test that keeps fruit out
// of leaves without physics (docs/scene-spec.md "foliage").
#pragma once

#include <Eigen/Core>
#include <vector>

#include "scene/mesh.h"

namespace berrysynth::scene {

struct Sphere {
    Eigen::Vector3f centre;
    float radius_m = 0;
};

// Spheres that together hold every vertex of `mesh`: one per slab of the mesh's z extent, slabs
// half as thick as the mesh is wide (at most kMaxCoveringSpheres), each centred on its slab's
// bounding box. For a fruit (model +Z along stem-to-tip) this is its shape along the axis, so
// that long berries and stalks are placed by their full extent.
constexpr int kMaxCoveringSpheres = 16;
std::vector<Sphere> CoveringSpheres(const Mesh& mesh);

class OccupancyGrid {
public:
    // Marks every cell of edge `cell_m` that holds a vertex, an edge midpoint or a triangle
    // centroid; exact for triangles smaller than a cell, which leaf meshes are at any lod.
    OccupancyGrid(const Mesh& mesh, float cell_m);

    // Conservative: true if any occupied cell overlaps the sphere (model coordinates).
    bool IntersectsSphere(const Eigen::Vector3f& centre, float radius_m) const;

private:
    Eigen::Vector3i Cell(const Eigen::Vector3f& p) const;

    float cell_m_;
    // One bit per cell of the box that holds every occupied cell (x fastest): a lookup is an
    // index, not a hash (the placement test asks for thousands of cells a frame).
    Eigen::Vector3i lo_ = Eigen::Vector3i::Zero(), size_ = Eigen::Vector3i::Zero();
    std::vector<bool> occupied_;
};

}  // namespace berrysynth::scene
