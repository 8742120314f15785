// What `berrysynth inspect` reports about a mesh: size, a units guess, principal axes and a
// suggested fruit axis (stem and tip) for a strawberry-like mesh.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "scene/mesh.h"

namespace berrysynth::scene {

struct MeshInspection {
    Bounds bounds;  // mesh coordinates
    // The unit the mesh seems to use, judged from its largest extent times `scale` against a
    // strawberry's 1-10 cm: "metres", "centimetres" or "millimetres"; `suggested_scale` is the
    // spec `scale` that makes it metres.
    std::string units_guess;
    double suggested_scale = 1;
    // Principal axes of the surface (area-weighted covariance of the triangles), largest spread
    // first: unit directions and standard deviations in mesh units.
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    std::array<Eigen::Vector3d, 3> principal_axes;
    std::array<double, 3> principal_sd{};
    // The suggested fruit axis, mesh coordinates. The axis line is the surface's best axis of
    // revolution (the line most surface normals meet, robust to achenes and sepals; refitted
    // without a stalk). The stem is where that line, from inside the fruit, crosses the surface
    // at the cavity end (the calyx centre); the tip is the vertex farthest along it at the other
    // end (the apex). Without a cavity, the narrower end is the tip. Measured on make-berry's
    // berries: within 1 degree of the true axis unbent, 1.6 with the stalk, 5 bent by 0.1.
    Eigen::Vector3d stem = Eigen::Vector3d::Zero();
    Eigen::Vector3d tip = Eigen::Vector3d::Zero();
};

// The mesh must have triangles of positive total area (LoadMesh guarantees it). `scale` is the
// spec's: mesh units to metres, used only for the units guess.
MeshInspection InspectMesh(const Mesh& mesh, double scale = 1);

}  // namespace berrysynth::scene
