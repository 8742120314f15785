#include "scene/environment.h"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <thread>
#include <tuple>

#include "scene/color.h"
#include "scene/parallel.h"

namespace berrysynth::scene {
namespace {

constexpr double kPi = std::numbers::pi;

// Lambert's cosine kernel in SH, A_l / pi for bands 0, 1, 2 (Ramamoorthi and Hanrahan, eq. 8):
// it turns radiance coefficients into those of E(n) / pi.
constexpr float kCosineBand[kShCoefficients] = {1, 2.0f / 3, 2.0f / 3, 2.0f / 3, 0.25f,
                                                0.25f, 0.25f, 0.25f, 0.25f};

// The radiance coefficients times the cosine kernel, summed over every texel by its solid angle.
std::array<Eigen::Vector3f, kShCoefficients> ProjectAmbient(const Panorama& p) {
    const std::array<float, 256>& linear = Srgb8ToLinear();
    // Rows on every core, each summed on its own and the rows added in order: the same sum
    // whatever the cores.
    std::vector<std::array<Eigen::Vector3d, kShCoefficients>> rows(p.height);
    ParallelFor(p.height, static_cast<int>(std::thread::hardware_concurrency()), [&](size_t y) {
        const double v = (y + 0.5) / p.height;
        const double solid_angle = (2 * kPi / p.width) * (kPi / p.height) * std::sin(kPi * v);
        std::array<Eigen::Vector3d, kShCoefficients>& sum = rows[y];
        sum.fill(Eigen::Vector3d::Zero());
        const uint8_t* texel = p.rgb.data() + 3 * y * p.width;
        for (int x = 0; x < p.width; ++x, texel += 3) {
            const Eigen::Vector3f n = PanoramaDirection((x + 0.5) / p.width, v).cast<float>();
            const std::array<float, kShCoefficients> basis = ShBasis(n);
            const Eigen::Vector3d radiance(linear[texel[0]], linear[texel[1]], linear[texel[2]]);
            for (int k = 0; k < kShCoefficients; ++k) sum[k] += radiance * basis[k];
        }
        for (auto& s : sum) s *= solid_angle;
    });
    std::array<Eigen::Vector3d, kShCoefficients> total;
    total.fill(Eigen::Vector3d::Zero());
    for (const auto& row : rows) {
        for (int k = 0; k < kShCoefficients; ++k) total[k] += row[k];
    }
    std::array<Eigen::Vector3f, kShCoefficients> out;
    for (int k = 0; k < kShCoefficients; ++k) out[k] = total[k].cast<float>() * kCosineBand[k];
    return out;
}

std::shared_ptr<const Panorama> Decode(const std::filesystem::path& file, std::string& problem) {
    cv::Mat bgr;
    try {
        bgr = cv::imread(file.string(), cv::IMREAD_COLOR);
    } catch (const cv::Exception&) {
    }
    if (bgr.empty()) {
        problem = "cannot be decoded; re-save it as PNG or JPEG";
        return nullptr;
    }
    // 2:1 within 1 %: a panorama cropped or padded by a few pixels still maps its rows to
    // elevations close enough; anything else is not an equirectangular picture.
    if (std::abs(bgr.cols - 2.0 * bgr.rows) > 0.01 * bgr.cols) {
        problem = "is " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                  ", not an equirectangular panorama: its width must be twice its height, within 1 %";
        return nullptr;
    }
    if (bgr.cols > kMaxPanoramaWidth) {
        problem = "is " + std::to_string(bgr.cols) + " pixels wide, above the renderer's limit of " +
                  std::to_string(kMaxPanoramaWidth) + "; scale it down";
        return nullptr;
    }
    auto p = std::make_shared<Panorama>();
    p->file = file;
    p->width = bgr.cols;
    p->height = bgr.rows;
    p->rgb.resize(3 * static_cast<size_t>(p->width) * p->height);
    for (int y = 0; y < p->height; ++y) {
        const cv::Vec3b* in = bgr.ptr<cv::Vec3b>(y);
        uint8_t* out = p->rgb.data() + 3 * static_cast<size_t>(y) * p->width;
        for (int x = 0; x < p->width; ++x) {
            for (int c = 0; c < 3; ++c) out[3 * x + c] = in[x][2 - c];
        }
    }
    p->ambient_sh = ProjectAmbient(*p);
    return p;
}

}  // namespace

Eigen::Vector2d PanoramaPosition(const Eigen::Vector3d& direction) {
    const Eigen::Vector3d d = direction.normalized();
    return {0.5 - std::atan2(d.y(), d.x()) / (2 * kPi), std::acos(std::clamp(d.z(), -1.0, 1.0)) / kPi};
}

Eigen::Vector3d PanoramaDirection(double u, double v) {
    const double azimuth = 2 * kPi * (0.5 - u), polar = kPi * v;
    return {std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth), std::cos(polar)};
}

std::array<float, kShCoefficients> ShBasis(const Eigen::Vector3f& n) {
    const float x = n.x(), y = n.y(), z = n.z();
    return {0.282095f,
            0.488603f * y, 0.488603f * z, 0.488603f * x,
            1.092548f * x * y, 1.092548f * y * z, 0.315392f * (3 * z * z - 1),
            1.092548f * x * z, 0.546274f * (x * x - y * y)};
}

Eigen::Vector3f AmbientLight(const Panorama& panorama, const Eigen::Vector3f& n) {
    const std::array<float, kShCoefficients> basis = ShBasis(n);
    Eigen::Vector3f e = Eigen::Vector3f::Zero();
    for (int k = 0; k < kShCoefficients; ++k) e += panorama.ambient_sh[k] * basis[k];
    return e.cwiseMax(0.0f);
}

std::shared_ptr<const Panorama> LoadPanorama(const std::filesystem::path& file,
                                             std::string& problem) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) {
        problem = "not found";
        return nullptr;
    }
    // A process loads one spec several times (a sweep plans every point, then renders it; bench
    // reads the camera first): each file, as it is on disk, is decoded and projected once.
    static std::mutex mutex;
    static std::map<std::tuple<std::string, std::filesystem::file_time_type, uintmax_t>,
                    std::shared_ptr<const Panorama>>
        loaded;
    const auto key = std::make_tuple(std::filesystem::weakly_canonical(file, ec).string(),
                                     std::filesystem::last_write_time(file, ec),
                                     std::filesystem::file_size(file, ec));
    std::lock_guard lock(mutex);
    if (const auto it = loaded.find(key); it != loaded.end()) return it->second;
    std::shared_ptr<const Panorama> p = Decode(file, problem);
    if (p) loaded.emplace(key, p);
    return p;
}

}  // namespace berrysynth::scene
