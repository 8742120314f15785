#include "tests/renderer/test_scenes.h"

#include <fstream>

#include <cmath>
#include <numbers>

namespace berrysynth::testing {

std::shared_ptr<const scene::Asset> SphereAsset(double radius, int rings, int segments, uint32_t id) {
    scene::Asset a;
    a.id = id;
    a.name = "test:sphere";
    scene::Mesh& m = a.mesh;
    const float r = static_cast<float>(radius);
    m.positions.push_back({0, 0, -r});
    for (int i = 1; i < rings; ++i) {
        const double theta = std::numbers::pi * i / rings;
        for (int j = 0; j < segments; ++j) {
            const double phi = 2 * std::numbers::pi * j / segments;
            m.positions.push_back({static_cast<float>(radius * std::sin(theta) * std::cos(phi)),
                                   static_cast<float>(radius * std::sin(theta) * std::sin(phi)),
                                   static_cast<float>(-radius * std::cos(theta))});
        }
    }
    m.positions.push_back({0, 0, r});
    const int top = static_cast<int>(m.positions.size()) - 1;
    for (int j = 0; j < segments; ++j) m.triangles.push_back({0, 1 + (j + 1) % segments, 1 + j});
    for (int i = 0; i < rings - 2; ++i) {
        for (int j = 0; j < segments; ++j) {
            const int a0 = 1 + i * segments + j, b0 = 1 + i * segments + (j + 1) % segments;
            m.triangles.push_back({a0, b0, b0 + segments});
            m.triangles.push_back({a0, b0 + segments, a0 + segments});
        }
    }
    const int base = 1 + (rings - 2) * segments;
    for (int j = 0; j < segments; ++j) m.triangles.push_back({base + j, base + (j + 1) % segments, top});
    m.colors.assign(m.positions.size(), Eigen::Vector3f(0.6f, 0.05f, 0.05f));
    scene::ComputeVertexNormals(m);
    a.axis = scene::FruitAxis{{0, 0, -r}, {0, 0, r}};
    a.fruit.length_m = a.fruit.width_m = 2 * radius;
    return std::make_shared<const scene::Asset>(std::move(a));
}

std::shared_ptr<const scene::Asset> SquareAsset(double half_size_m, uint32_t id, float grey) {
    scene::Asset a;
    a.id = id;
    a.name = "test:square";
    const float h = static_cast<float>(half_size_m);
    a.mesh.positions = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
    a.mesh.normals.assign(4, Eigen::Vector3f(0, 0, -1));
    a.mesh.colors.assign(4, Eigen::Vector3f(grey, grey, grey));
    a.mesh.triangles = {{0, 2, 1}, {0, 3, 2}};
    return std::make_shared<const scene::Asset>(std::move(a));
}

scene::FrameDescription AxisFrame(int width, int height, double f) {
    scene::FrameDescription frame;
    frame.camera.width = width;
    frame.camera.height = height;
    frame.camera.fx = frame.camera.fy = f;
    frame.camera.cx = (width - 1) / 2.0;
    frame.camera.cy = (height - 1) / 2.0;
    frame.world_from_camera = Eigen::Isometry3d::Identity();
    frame.background = {0.2f, 0.3f, 0.4f};
    frame.ambient_sky = frame.ambient_ground = {0.3f, 0.3f, 0.3f};
    scene::Light light;
    light.direction_world = Eigen::Vector3d(0, 0.3, 1).normalized();
    light.radiance = {2, 2, 2};
    frame.lights.push_back(light);
    return frame;
}

void WritePpm(const std::filesystem::path& file, const cv::Mat& bgr) {
    std::ofstream out(file, std::ios::binary);
    out << "P6\n" << bgr.cols << " " << bgr.rows << "\n255\n";
    for (int y = 0; y < bgr.rows; ++y) {
        for (int x = 0; x < bgr.cols; ++x) {
            const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
            out.put(static_cast<char>(p[2]))
                .put(static_cast<char>(p[1]))
                .put(static_cast<char>(p[0]));
        }
    }
}

}  // namespace berrysynth::testing
