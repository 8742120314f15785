#include "scene/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "scene/error.h"

namespace berrysynth::scene {

std::vector<Sphere> CoveringSpheres(const Mesh& mesh) {
    BERRYSYNTH_CHECK(!mesh.positions.empty());
    const Bounds b = ComputeBounds(mesh);
    const Eigen::Vector3f size = b.Size();
    const float width = std::max({size.x(), size.y(), 1e-6f});
    const int slabs = std::clamp(static_cast<int>(std::ceil(2 * size.z() / width)), 1, kMaxCoveringSpheres);
    const float thickness = std::max(size.z() / slabs, 1e-9f);
    const auto slab_of = [&](const Eigen::Vector3f& p) {
        return std::clamp(static_cast<int>((p.z() - b.min.z()) / thickness), 0, slabs - 1);
    };
    std::vector<Bounds> slab_bounds(slabs, Bounds{Eigen::Vector3f::Constant(INFINITY),
                                                  Eigen::Vector3f::Constant(-INFINITY)});
    for (const Eigen::Vector3f& p : mesh.positions) {
        Bounds& s = slab_bounds[slab_of(p)];
        s.min = s.min.cwiseMin(p);
        s.max = s.max.cwiseMax(p);
    }
    std::vector<Sphere> per_slab(slabs);
    for (int k = 0; k < slabs; ++k) per_slab[k].centre = slab_bounds[k].Centre();
    for (const Eigen::Vector3f& p : mesh.positions) {
        Sphere& s = per_slab[slab_of(p)];
        s.radius_m = std::max(s.radius_m, (p - s.centre).norm());
    }
    std::vector<Sphere> spheres;
    for (int k = 0; k < slabs; ++k) {
        if (slab_bounds[k].min.x() <= slab_bounds[k].max.x()) spheres.push_back(per_slab[k]);
    }
    return spheres;
}

OccupancyGrid::OccupancyGrid(const Mesh& mesh, float cell_m) : cell_m_(cell_m) {
    BERRYSYNTH_CHECK(cell_m > 0);
    const auto for_each_cell = [&](const auto& use) {
        for (const Eigen::Vector3i& t : mesh.triangles) {
            const Eigen::Vector3f& a = mesh.positions[t[0]];
            const Eigen::Vector3f& b = mesh.positions[t[1]];
            const Eigen::Vector3f& c = mesh.positions[t[2]];
            for (const Eigen::Vector3f& p : {a, b, c, Eigen::Vector3f(0.5f * (a + b)), Eigen::Vector3f(0.5f * (b + c)),
                                             Eigen::Vector3f(0.5f * (c + a)), Eigen::Vector3f((a + b + c) / 3)}) {
                use(Cell(p));
            }
        }
    };
    if (mesh.triangles.empty()) return;
    Eigen::Vector3i lo = Eigen::Vector3i::Constant(std::numeric_limits<int>::max());
    Eigen::Vector3i hi = Eigen::Vector3i::Constant(std::numeric_limits<int>::min());
    for_each_cell([&](const Eigen::Vector3i& cell) {
        lo = lo.cwiseMin(cell);
        hi = hi.cwiseMax(cell);
    });
    lo_ = lo;
    size_ = hi - lo + Eigen::Vector3i::Ones();
    occupied_.assign(static_cast<size_t>(size_.x()) * size_.y() * size_.z(), false);
    for_each_cell([&](const Eigen::Vector3i& cell) {
        const Eigen::Vector3i i = cell - lo_;
        occupied_[(static_cast<size_t>(i.z()) * size_.y() + i.y()) * size_.x() + i.x()] = true;
    });
}

bool OccupancyGrid::IntersectsSphere(const Eigen::Vector3f& centre, float radius_m) const {
    // Cells outside the box are empty.
    const Eigen::Vector3i lo = Cell(centre.array() - radius_m).cwiseMax(lo_);
    const Eigen::Vector3i hi = Cell(centre.array() + radius_m).cwiseMin(lo_ + size_ - Eigen::Vector3i::Ones());
    for (int z = lo.z(); z <= hi.z(); ++z) {
        for (int y = lo.y(); y <= hi.y(); ++y) {
            const size_t row = (static_cast<size_t>(z - lo_.z()) * size_.y() + (y - lo_.y())) * size_.x();
            for (int x = lo.x(); x <= hi.x(); ++x) {
                // The cell's nearest point to the centre decides whether it overlaps the sphere.
                const Eigen::Vector3f cell_lo = Eigen::Vector3f(x, y, z) * cell_m_;
                const Eigen::Vector3f cell_hi = cell_lo + Eigen::Vector3f::Constant(cell_m_);
                const Eigen::Vector3f nearest = centre.cwiseMax(cell_lo).cwiseMin(cell_hi);
                if ((nearest - centre).squaredNorm() > radius_m * radius_m) continue;
                if (occupied_[row + (x - lo_.x())]) return true;
            }
        }
    }
    return false;
}

Eigen::Vector3i OccupancyGrid::Cell(const Eigen::Vector3f& p) const {
    return {static_cast<int>(std::floor(p.x() / cell_m_)), static_cast<int>(std::floor(p.y() / cell_m_)),
            static_cast<int>(std::floor(p.z() / cell_m_))};
}

}  // namespace berrysynth::scene
