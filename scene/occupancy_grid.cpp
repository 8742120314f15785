#include "scene/occupancy_grid.h"

#include <cmath>

#include "scene/error.h"

namespace berrysynth::scene {

OccupancyGrid::OccupancyGrid(const Mesh& mesh, float cell_m) : cell_m_(cell_m) {
    BERRYSYNTH_CHECK(cell_m > 0);
    for (const Eigen::Vector3i& t : mesh.triangles) {
        const Eigen::Vector3f& a = mesh.positions[t[0]];
        const Eigen::Vector3f& b = mesh.positions[t[1]];
        const Eigen::Vector3f& c = mesh.positions[t[2]];
        for (const Eigen::Vector3f& p : {a, b, c, Eigen::Vector3f(0.5f * (a + b)), Eigen::Vector3f(0.5f * (b + c)),
                                         Eigen::Vector3f(0.5f * (c + a)), Eigen::Vector3f((a + b + c) / 3)}) {
            occupied_.insert(Key(Cell(p)));
        }
    }
}

bool OccupancyGrid::IntersectsSphere(const Eigen::Vector3f& centre, float radius_m) const {
    const Eigen::Vector3i lo = Cell(centre.array() - radius_m);
    const Eigen::Vector3i hi = Cell(centre.array() + radius_m);
    for (int x = lo.x(); x <= hi.x(); ++x) {
        for (int y = lo.y(); y <= hi.y(); ++y) {
            for (int z = lo.z(); z <= hi.z(); ++z) {
                // The cell's nearest point to the centre decides whether it overlaps the sphere.
                const Eigen::Vector3f cell_lo = Eigen::Vector3f(x, y, z) * cell_m_;
                const Eigen::Vector3f cell_hi = cell_lo + Eigen::Vector3f::Constant(cell_m_);
                const Eigen::Vector3f nearest = centre.cwiseMax(cell_lo).cwiseMin(cell_hi);
                if ((nearest - centre).squaredNorm() > radius_m * radius_m) continue;
                if (occupied_.count(Key({x, y, z}))) return true;
            }
        }
    }
    return false;
}

uint64_t OccupancyGrid::Key(const Eigen::Vector3i& cell) {
    // 21 bits per axis: ±1 M cells, ±5 km at 5 mm.
    const auto part = [](int v) { return static_cast<uint64_t>(v + (1 << 20)) & 0x1FFFFF; };
    return part(cell.x()) | part(cell.y()) << 21 | part(cell.z()) << 42;
}

Eigen::Vector3i OccupancyGrid::Cell(const Eigen::Vector3f& p) const {
    return {static_cast<int>(std::floor(p.x() / cell_m_)), static_cast<int>(std::floor(p.y() / cell_m_)),
            static_cast<int>(std::floor(p.z() / cell_m_))};
}

}  // namespace berrysynth::scene
