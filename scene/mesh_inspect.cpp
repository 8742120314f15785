#include "scene/mesh_inspect.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "scene/error.h"

namespace berrysynth::scene {
namespace {

// One triangle as a surface sample: centroid (relative to the surface centroid), unit normal, area.
struct Sample {
    Eigen::Vector3d x;
    Eigen::Vector3d n;
    double area;
};

// The line that the samples' normal lines meet best, as a unit direction and the point on it
// nearest the centroid. A normal line (x, n) meets the line (a, a0) (Plücker moment a0 = p x a)
// when a . (x x n) + a0 . n = 0 (Pottmann and Wallner's line-geometric test for a surface of
// revolution). Minimising the weighted squares over a0 leaves the smallest eigenvector of a 3 x 3
// Schur complement for a. Achenes and sepals are not part of the revolution: a few reweighting
// rounds (Cauchy weights on the residual) let the body decide.
void FitRevolutionAxis(const std::vector<Sample>& samples, Eigen::Vector3d& a, Eigen::Vector3d& point) {
    std::vector<double> weight(samples.size());
    for (size_t i = 0; i < samples.size(); ++i) weight[i] = samples[i].area;
    Eigen::Vector3d a0 = Eigen::Vector3d::Zero();
    for (int round = 0; round < 6; ++round) {
        Eigen::Matrix3d A = Eigen::Matrix3d::Zero(), B = Eigen::Matrix3d::Zero(), C = Eigen::Matrix3d::Zero();
        for (size_t i = 0; i < samples.size(); ++i) {
            const Eigen::Vector3d m = samples[i].x.cross(samples[i].n);
            A += weight[i] * m * m.transpose();
            B += weight[i] * m * samples[i].n.transpose();
            C += weight[i] * samples[i].n * samples[i].n.transpose();
        }
        const Eigen::Matrix3d c_inv_bt = C.ldlt().solve(B.transpose());
        const Eigen::Matrix3d schur = A - B * c_inv_bt;
        a = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(0.5 * (schur + schur.transpose())).eigenvectors().col(0);
        a0 = -c_inv_bt * a;
        std::vector<double> residual(samples.size());
        for (size_t i = 0; i < samples.size(); ++i) residual[i] = std::abs(a.dot(samples[i].x.cross(samples[i].n)) + a0.dot(samples[i].n));
        std::vector<double> sorted = residual;
        std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
        const double sigma = std::max(2 * sorted[sorted.size() / 2], 1e-300);
        for (size_t i = 0; i < samples.size(); ++i) weight[i] = samples[i].area / (1 + std::pow(residual[i] / sigma, 2));
    }
    point = a.cross(a0);  // the foot of the centroid (the origin here) on the line
}

// Distance from `origin` (relative to `centre`) along the unit `direction` to the first triangle
// the ray crosses (Möller-Trumbore), or infinity.
double FirstCrossing(const Mesh& mesh, const Eigen::Vector3d& centre, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) {
    double nearest = INFINITY;
    for (const Eigen::Vector3i& t : mesh.triangles) {
        const Eigen::Vector3d p0 = mesh.positions[t[0]].cast<double>() - centre;
        const Eigen::Vector3d e1 = mesh.positions[t[1]].cast<double>() - centre - p0, e2 = mesh.positions[t[2]].cast<double>() - centre - p0;
        const Eigen::Vector3d h = direction.cross(e2);
        const double det = e1.dot(h);
        if (std::abs(det) < 1e-300) continue;
        const Eigen::Vector3d s = origin - p0;
        const double u = s.dot(h) / det;
        if (u < 0 || u > 1) continue;
        const Eigen::Vector3d q = s.cross(e1);
        const double v = direction.dot(q) / det;
        if (v < 0 || u + v > 1) continue;
        const double d = e2.dot(q) / det;
        if (d > 0) nearest = std::min(nearest, d);
    }
    return nearest;
}

// The suggested stem and tip (see MeshInspection) from the axis the samples (relative to
// `centroid`) give and the mesh's extent along it.
void SuggestAxis(const Mesh& mesh, const Eigen::Vector3d& centroid, const std::vector<Sample>& samples, Eigen::Vector3d& stem,
                 Eigen::Vector3d& tip) {
    Eigen::Vector3d a, foot;
    FitRevolutionAxis(samples, a, foot);
    // Along the axis t, off it rho (relative to the centroid, as the samples).
    const auto along = [&](const Eigen::Vector3d& x) { return a.dot(x - foot); };
    const auto off = [&](const Eigen::Vector3d& x) { return (x - foot - along(x) * a).norm(); };
    double t_min = INFINITY, t_max = -INFINITY;
    for (const Eigen::Vector3f& p : mesh.positions) {
        t_min = std::min(t_min, along(p.cast<double>() - centroid));
        t_max = std::max(t_max, along(p.cast<double>() - centroid));
    }
    // Which end is the tip. A calyx sits in a cavity: from inside the fruit along the axis the
    // surface is crossed at the calyx centre, well short of the end of the mesh (the shoulders,
    // sepals or a stalk reach further), while toward the tip the crossing is the apex, the end.
    // Where that does not tell (no cavity), the narrower end is the tip: the smaller mean distance
    // from the axis of the surface within a fifth of the length of each end.
    const double hit_max = FirstCrossing(mesh, centroid, foot, a), hit_min = FirstCrossing(mesh, centroid, foot, -a);
    const double gap_max = t_max - std::min(hit_max, t_max), gap_min = -t_min - std::min(hit_min, -t_min);
    bool tip_at_max;
    if (std::abs(gap_max - gap_min) > 0.05 * (t_max - t_min)) {
        tip_at_max = gap_max < gap_min;
    } else {
        const double band = 0.2 * (t_max - t_min);
        double rho_low = 0, area_low = 0, rho_high = 0, area_high = 0;
        for (const Sample& s : samples) {
            const double t = along(s.x), rho = off(s.x);
            if (t < t_min + band) rho_low += s.area * rho, area_low += s.area;
            if (t > t_max - band) rho_high += s.area * rho, area_high += s.area;
        }
        tip_at_max = rho_high * area_low < rho_low * area_high;
    }
    // The tip: the extreme vertex of its end. The stem: the crossing at the other end (the calyx
    // centre), or that end of the mesh if the ray leaves it without one (an open top).
    const double stem_distance = std::min(tip_at_max ? hit_min : hit_max, tip_at_max ? -t_min : t_max);
    if (!tip_at_max) a = -a;  // a now points from stem to tip
    stem = centroid + foot - stem_distance * a;
    double t_tip = -INFINITY;
    for (const Eigen::Vector3f& p : mesh.positions) {
        if (along(p.cast<double>() - centroid) > t_tip) {
            t_tip = along(p.cast<double>() - centroid);
            tip = p.cast<double>();
        }
    }
}

}  // namespace

MeshInspection InspectMesh(const Mesh& mesh, double scale) {
    BERRYSYNTH_CHECK(!mesh.triangles.empty() && scale > 0);
    MeshInspection r;
    r.bounds = ComputeBounds(mesh);

    struct Unit {
        const char* name;
        double metres;
    };
    const double extent = r.bounds.Size().cast<double>().maxCoeff() * scale;
    const Unit units[] = {{"metres", 1}, {"centimetres", 0.01}, {"millimetres", 0.001}};
    const auto misfit = [&](const Unit& u) { return std::abs(std::log(extent * u.metres / 0.04)); };  // 4 cm: a typical berry
    const Unit& unit = *std::min_element(std::begin(units), std::end(units), [&](const Unit& p, const Unit& q) { return misfit(p) < misfit(q); });
    r.units_guess = unit.name;
    r.suggested_scale = scale * unit.metres;

    std::vector<Sample> samples;
    double total_area = 0;
    for (const Eigen::Vector3i& t : mesh.triangles) {
        const Eigen::Vector3d p0 = mesh.positions[t[0]].cast<double>(), p1 = mesh.positions[t[1]].cast<double>(), p2 = mesh.positions[t[2]].cast<double>();
        const Eigen::Vector3d cross = (p1 - p0).cross(p2 - p0);
        const double area = 0.5 * cross.norm();
        if (!(area > 0)) continue;
        samples.push_back({(p0 + p1 + p2) / 3, cross.normalized(), area});
        total_area += area;
        r.centroid += area * samples.back().x;
    }
    r.centroid /= total_area;
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (Sample& s : samples) {
        s.x -= r.centroid;
        covariance += s.area * s.x * s.x.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca(covariance / total_area);
    for (int k = 0; k < 3; ++k) {
        r.principal_axes[k] = pca.eigenvectors().col(2 - k);
        r.principal_sd[k] = std::sqrt(std::max(0.0, pca.eigenvalues()[2 - k]));
    }

    SuggestAxis(mesh, r.centroid, samples, r.stem, r.tip);
    // A stalk on the mesh is a surface of revolution of its own and tilts the fit (by up to 20
    // degrees on round berries): fit again without the surface more than 0.3 fruit lengths beyond
    // the stem (measured: 1.6 degrees at worst then; a tighter cut let a tilted first fit cut
    // into the shoulders of oblate berries).
    const Eigen::Vector3d axis = (r.tip - r.stem).normalized();
    std::vector<Sample> fruit;
    for (const Sample& s : samples) {
        if (axis.dot(s.x + r.centroid - r.stem) > -0.3 * (r.tip - r.stem).norm()) fruit.push_back(s);
    }
    if (fruit.size() < samples.size()) SuggestAxis(mesh, r.centroid, fruit, r.stem, r.tip);
    return r;
}

}  // namespace berrysynth::scene
