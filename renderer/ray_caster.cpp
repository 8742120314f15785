#include "renderer/ray_caster.h"

#include <embree3/rtcore.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <thread>

#include "renderer/asset_cache.h"
#include "scene/error.h"

namespace berrysynth::renderer {
namespace {

void OnEmbreeError(void* user, RTCError code, const char* message) {
    auto* last = static_cast<std::string*>(user);
    *last = "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (message ? message : "");
}

constexpr int kBand = 8;  // rows a thread casts at a time: a multiple of the packets' 4

// Packets of 4x4 pixels: 16 rays, AVX-512's width (Embree splits them on AVX2); on the foliage
// bench frame they cast in 25 % less time than 4x2 packets of 8.
constexpr int kTileW = 4, kTileH = 4;

// Sets lane i of `ray`: from `origin` along `direction` up to t = far, seeing the geometry whose
// mask shares a bit with `mask`.
void SetRay(RTCRay16& ray, int i, const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float far, unsigned mask) {
    ray.org_x[i] = origin.x(), ray.org_y[i] = origin.y(), ray.org_z[i] = origin.z();
    ray.dir_x[i] = direction.x(), ray.dir_y[i] = direction.y(), ray.dir_z[i] = direction.z();
    ray.tnear[i] = 0.0f;
    ray.tfar[i] = far;
    ray.time[i] = 0.0f;
    ray.mask[i] = mask;
    ray.id[i] = 0;
    ray.flags[i] = 0;
}

// The direction (camera z = 1) of the camera ray through pixel coordinates (x, y), pixel (u, v)'s
// centre at (u, v).
Eigen::Vector3f PixelDirection(const scene::CameraIntrinsics& k, double x, double y) {
    return {static_cast<float>((x - k.cx) / k.fx), static_cast<float>((y - k.cy) / k.fy), 1.0f};
}

// Fills `ray` with the camera rays through the tile of pixels at (tx, ty), those inside
// [x_end, y_end) valid, in coordinates where the camera centre is `origin` and its axes the
// columns of `rotation`. Directions have camera z = 1, so a hit's t is its z-depth.
void CameraRays(const scene::CameraIntrinsics& k, int tx, int ty, int x_end, int y_end, const Eigen::Vector3f& origin,
                const Eigen::Matrix3f& rotation, RTCRay16& ray, int (&valid)[16]) {
    for (int i = 0; i < 16; ++i) {
        const int x = tx + i % kTileW, y = ty + i / kTileW;
        valid[i] = x < x_end && y < y_end ? -1 : 0;
        const Eigen::Vector3f d = rotation * PixelDirection(k, x, y);
        SetRay(ray, i, origin, d, std::numeric_limits<float>::infinity(), 0xFFFFFFFF);
    }
}

constexpr unsigned kCasterMask = 1, kGroundMask = 2;

// What the alpha filter of a textured mesh's geometry needs: its own copies, since a cached BVH
// may outlive the asset it was built from.
struct AlphaMask {
    std::shared_ptr<const scene::Texture> texture;
    std::vector<Eigen::Vector2f> corner_uvs;  // 3 per triangle
};

// Embree's intersection and occlusion filter for packets of any width: a hit on a hole of the
// texture (Texture::Covers, the raster's discard rule) is rejected and the ray goes on.
void AlphaFilter(const RTCFilterFunctionNArguments* args) {
    const auto* mask = static_cast<const AlphaMask*>(args->geometryUserPtr);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
        const float b1 = RTCHitN_u(args->hit, args->N, i), b2 = RTCHitN_v(args->hit, args->N, i);
        const Eigen::Vector2f* uv = &mask->corner_uvs[3 * static_cast<size_t>(prim)];
        const Eigen::Vector2f at = (1.0f - b1 - b2) * uv[0] + b1 * uv[1] + b2 * uv[2];
        if (!mask->texture->Covers(at.x(), at.y())) args->valid[i] = 0;
    }
}

// A bottom-level BVH and, for a mesh with a texture, its alpha filter's data.
struct Blas {
    RTCScene scene = nullptr;
    std::unique_ptr<AlphaMask> alpha;
};

// A light that casts shadows, in camera coordinates: the direction towards it, or its position.
struct ShadowedLight {
    bool directional;
    Eigen::Vector3f vector;
    cv::Mat* mask;
};

// The frame that Begin() set up for CastRows().
struct Job {
    const scene::FrameDescription* frame = nullptr;
    cv::Mat* instance_ids = nullptr;
    cv::Mat* depth_m = nullptr;
    cv::Mat* normals = nullptr;
    std::vector<Eigen::Matrix3f> camera_from_object;  // per instance, for the normals
    std::vector<ShadowedLight> lights;
    cv::Mat* occlusion = nullptr;  // the ambient occlusion mask, with frame->quality.occlusion_rays
    // Per instance, where the frame has a translucent one: its translucency; and the mask of it.
    std::vector<float> translucency;
    cv::Mat* translucency_mask = nullptr;
    std::atomic<int> next_band{0};  // of kBand rows
    // BeginSubpixels' rays.
    const std::vector<cv::Point>* subpixel_pixels = nullptr;
    int subpixels_per_side = 0;
    std::vector<SubpixelHit>* subpixel_hits = nullptr;
    std::atomic<size_t> next_packet{0};  // of 16 rays
};

// Ray k of `rays` from the surface at pixel (x, y) with unit normal n: cosine-weighted about n,
// stratified in the polar term, the pattern turned per pixel by a hash of its coordinates (the
// same on any thread, so frames are byte-identical) for FilterOcclusion to average.
Eigen::Vector3f OcclusionRay(int x, int y, int k, int rays, const Eigen::Vector3f& n) {
    uint32_t h = static_cast<uint32_t>(x) * 0x8da6b343u ^ static_cast<uint32_t>(y) * 0xd8163841u;
    h = (h ^ (h >> 15)) * 0x2c1b3c6du;
    h ^= h >> 12;
    const float jitter = static_cast<float>(h & 0xFFFF) / 65536.0f, turn = static_cast<float>(h >> 16) / 65536.0f;
    const float u1 = (static_cast<float>(k) + jitter) / static_cast<float>(rays);
    const float phi = 2.0f * 3.14159265f * (turn + 0.618034f * static_cast<float>(k));
    const float r = std::sqrt(u1);
    // An orthonormal frame about n (Duff et al. 2017).
    const float s = std::copysign(1.0f, n.z());
    const float a = -1.0f / (s + n.z()), b = n.x() * n.y() * a;
    const Eigen::Vector3f t1(1.0f + s * n.x() * n.x() * a, s * b, -s * n.x()), t2(b, s + n.y() * n.y() * a, -n.y());
    return r * std::cos(phi) * t1 + r * std::sin(phi) * t2 + std::sqrt(std::max(0.0f, 1.0f - u1)) * n;
}

// The interpolated vertex normal at lane i's hit, in camera coordinates, facing the ray's origin
// (leaves are seen from both sides).
cv::Vec3f ShadingNormal(const Job& job, const RTCRayHit16& rh, int i) {
    const unsigned inst = rh.hit.instID[0][i];
    const scene::Mesh& mesh = job.frame->instances[inst].asset->mesh;
    const Eigen::Vector3i& t = mesh.triangles[rh.hit.primID[i]];
    const float u = rh.hit.u[i], v = rh.hit.v[i];
    Eigen::Vector3f n = job.camera_from_object[inst] * ((1 - u - v) * mesh.normals[t[0]] + u * mesh.normals[t[1]] + v * mesh.normals[t[2]]);
    if (n.dot(Eigen::Vector3f(rh.ray.dir_x[i], rh.ray.dir_y[i], rh.ray.dir_z[i])) > 0) n = -n;
    n.normalize();
    return {n.x(), n.y(), n.z()};
}

// The light's transmittance through a translucent surface's own flesh: exp(-d / kFleshDepthM),
// d the length of the shadow ray inside the instance the pixel sees. The diffusion length is
// UNVERIFIED: reference/strawberry.md asks for subsurface scattering and gives no optical
// coefficients. 5 mm, chosen on docs/pictures/translucency.png, makes a backlit berry glow
// within a few millimetres of its outline and lets most light through a sepal (0.2-0.4 mm).
constexpr float kFleshDepthM = 0.005f;
// Surfaces a shadow ray may cross on its own instance (entering and leaving count one each)
// before it counts as stopped: a procedural berry's body, its achenes and sepals are closed
// shells that overlap, and a ray through a sepal into the body crosses six.
constexpr int kMaxCrossings = 12;

// For the lanes of `flesh`, the light's transmittance (Job::translucency): the shadow ray from
// the lane's surface towards the light is intersected again and again, each hit on the
// instance that the pixel sees entering one of its closed shells (the triangle, counter-
// clockwise seen from outside, faces the ray) or leaving one, until it reaches the light (the
// transmittance of the length inside any shell), hits another caster (0), or has crossed
// kMaxCrossings surfaces (0). Shells may overlap (achenes and sepals sit in the body): the ray
// is inside while it has entered more shells than it has left. A ray that leaves a shell it was
// not seen to enter started inside it; one that reaches the light inside a shell slipped
// between the triangles of its far side (a vertex that many share, a pole), and gets 0.
void ThroughFlesh(RTCScene top, const Job& job, const RTCRayHit16& seen, const int (&flesh)[16],
                  const Eigen::Vector3f (&surface)[16], const ShadowedLight& light, float (&out)[16]) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    alignas(64) RTCRayHit16 rh;
    alignas(64) int active[16];
    float far[16], length_m[16], last[16], inside_m[16];
    int depth[16];  // shells entered and not left
    // The outward normal of lane i's hit, in camera coordinates (unnormalised).
    const auto outward = [&](const RTCRayHit16& h, int i) {
        const unsigned inst = h.hit.instID[0][i];
        const scene::Mesh& mesh = job.frame->instances[inst].asset->mesh;
        const Eigen::Vector3i& tri = mesh.triangles[h.hit.primID[i]];
        const Eigen::Vector3f& a = mesh.positions[tri[0]];
        return Eigen::Vector3f(job.camera_from_object[inst] * (mesh.positions[tri[1]] - a).cross(mesh.positions[tri[2]] - a));
    };
    for (int i = 0; i < 16; ++i) {
        active[i] = flesh[i];
        out[i] = 0;
        inside_m[i] = 0;
        // A point light's ray ends at the light (t = 1).
        const Eigen::Vector3f d = light.directional ? light.vector : Eigen::Vector3f(light.vector - surface[i]);
        far[i] = light.directional ? std::numeric_limits<float>::infinity() : 1.0f;
        length_m[i] = std::max(d.norm(), 1e-9f);
        SetRay(rh.ray, i, surface[i], d, far[i], kCasterMask);
        // Outside at its start, a few um in front of the surface it starts on: the ray enters
        // that surface first where it goes inwards (or slips through it between two triangles,
        // and is then seen to leave a shell it did not enter).
        depth[i] = 0;
        last[i] = 0;  // the ray's t at its last crossing
    }
    for (int crossing = 0; crossing < kMaxCrossings; ++crossing) {
        std::fill_n(rh.hit.geomID, 16, RTC_INVALID_GEOMETRY_ID);
        std::fill_n(rh.hit.instID[0], 16, RTC_INVALID_GEOMETRY_ID);
        rtcIntersect16(active, top, &context, &rh);
        bool any = false;
        for (int i = 0; i < 16; ++i) {
            if (!active[i]) continue;
            active[i] = 0;
            if (rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
                if (depth[i] == 0) out[i] = std::exp(-inside_m[i] / kFleshDepthM);
                continue;
            }
            const unsigned inst = rh.hit.instID[0][i];
            if (inst != seen.hit.instID[0][i]) continue;  // another caster: 0
            const float t = rh.ray.tfar[i];
            const bool entering = outward(rh, i).dot(Eigen::Vector3f(rh.ray.dir_x[i], rh.ray.dir_y[i], rh.ray.dir_z[i])) < 0;
            // Leaving with none entered: inside since the start, or since the last crossing.
            if (depth[i] > 0 || !entering) inside_m[i] += (t - last[i]) * length_m[i];
            depth[i] = entering ? depth[i] + 1 : std::max(depth[i] - 1, 0);
            last[i] = t;
            // On from just past the hit (20 um), towards the light again.
            rh.ray.tnear[i] = t + 2e-5f / length_m[i];
            rh.ray.tfar[i] = far[i];
            active[i] = -1;
            any = true;
        }
        if (!any) break;
    }
}

// The ambient occlusion of a packet's hits (Job::occlusion).
void CastOcclusion(RTCScene top, const Job& job, const RTCRayHit16& rh, const int (&hit)[16],
                   const Eigen::Vector3f (&surface)[16], int tx, int ty, const int (&valid)[16]) {
    const int rays = job.frame->quality.occlusion_rays;
    const float radius = static_cast<float>(job.frame->quality.occlusion_radius_m);
    bool any_hit = false;
    Eigen::Vector3f normal[16];
    int open[16] = {};
    for (int i = 0; i < 16; ++i) {
        if (!hit[i]) continue;
        any_hit = true;
        const cv::Vec3f n = ShadingNormal(job, rh, i);
        normal[i] = Eigen::Vector3f(n[0], n[1], n[2]);
        // A mesh's zero vertex normals (degenerate corners) interpolate to none: face the camera.
        if (!normal[i].allFinite()) normal[i] = -Eigen::Vector3f(rh.ray.dir_x[i], rh.ray.dir_y[i], rh.ray.dir_z[i]).normalized();
    }
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    alignas(64) RTCRay16 ray;
    alignas(64) int active[16];
    for (int k = 0; any_hit && k < rays; ++k) {
        for (int i = 0; i < 16; ++i) {
            active[i] = hit[i];
            SetRay(ray, i, surface[i], hit[i] ? OcclusionRay(tx + i % kTileW, ty + i / kTileW, k, rays, normal[i]) : Eigen::Vector3f::UnitZ(), radius, ~0u);
            // Off the surface it leaves, by the depth's float resolution and then some.
            if (hit[i]) ray.tnear[i] = 2e-4f * std::max(rh.ray.tfar[i], 0.05f);
        }
        rtcOccluded16(active, top, &context, &ray);
        for (int i = 0; i < 16; ++i) open[i] += hit[i] && ray.tfar[i] >= 0;
    }
    for (int i = 0; i < 16; ++i) {
        if (!valid[i]) continue;
        job.occlusion->at<uint8_t>(ty + i / kTileW, tx + i % kTileW) =
            hit[i] ? static_cast<uint8_t>((255 * open[i] + rays / 2) / rays) : 255;
    }
}

}  // namespace

struct RayCaster::Impl {
    int threads;
    std::string last_error;
    // Declared before the scenes so that it is released after them.
    std::unique_ptr<RTCDeviceTy, void (*)(RTCDevice)> device_owner{nullptr, rtcReleaseDevice};
    RTCDevice device = nullptr;
    AssetCache<Blas> blas{[](Blas& b) { rtcReleaseScene(b.scene); }};  // bottom level, by asset id
    RTCScene top = nullptr;
    Job job;
    // BVH builds run on the calling thread alone: Debian's Embree builds with TBB, whose workers
    // spin-yield after every top-level commit and so took CPU from the raster and the writer
    // threads; one-off asset BVHs and a top level of a few dozen instances do not need them.
    // Not the device's "threads=1": that caps all of TBB in the process (a global_control), and
    // OpenCV's parallel_for_ (StereoSGBM, the occlusion filter, defocus) ran on one thread.
    tbb::task_arena build_arena{1};

    void Commit(RTCScene s) {
        build_arena.execute([&] { rtcCommitScene(s); });
    }

    void Check(const char* what) {
        if (!last_error.empty()) {
            const std::string e = last_error;
            last_error.clear();
            ThrowIo(std::string(what) + ": " + e);
        }
    }

    RTCScene AssetScene(const scene::Asset& asset) { return blas.Get(asset.id, [&] { return BuildScene(asset.mesh); }).scene; }

    Blas BuildScene(const scene::Mesh& m) {
        Blas b;
        RTCScene s = b.scene = rtcNewScene(device);
        rtcSetSceneBuildQuality(s, RTC_BUILD_QUALITY_HIGH);
        RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.positions.size()));
        for (size_t i = 0; i < m.positions.size(); ++i) std::copy_n(m.positions[i].data(), 3, v + 3 * i);
        auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m.triangles.size()));
        for (size_t i = 0; i < m.triangles.size(); ++i) {
            for (int k = 0; k < 3; ++k) idx[3 * i + k] = static_cast<unsigned>(m.triangles[i][k]);
        }
        // Only meshes with holes pay for a filter: Embree calls it on every candidate hit.
        if (m.texture && m.texture->HasHoles()) {
            BERRYSYNTH_CHECK(m.uvs.size() == m.positions.size());
            b.alpha = std::make_unique<AlphaMask>();
            b.alpha->texture = m.texture;
            for (const Eigen::Vector3i& t : m.triangles) {
                for (int k = 0; k < 3; ++k) b.alpha->corner_uvs.push_back(m.uvs[t[k]]);
            }
            rtcSetGeometryUserData(g, b.alpha.get());
            rtcSetGeometryIntersectFilterFunction(g, AlphaFilter);
            rtcSetGeometryOccludedFilterFunction(g, AlphaFilter);
        }
        rtcCommitGeometry(g);
        rtcAttachGeometry(s, g);
        rtcReleaseGeometry(g);
        Commit(s);
        Check("building the BVH of a mesh");
        return b;
    }
};

RayCaster::RayCaster(int threads) : impl_(std::make_unique<Impl>()) {
    impl_->threads = std::max(1, threads);
    // BVH builds run on one thread (Impl::Commit); rays are traced by the threads that call
    // CastRows and CastSubpixels. The kernels are AVX2's at most: Embree's AVX-512 ones round
    // some hits differently (1 to 3 pixels of a 640x480 frame one depth unit, 1 mm, apart: 8 of
    // the golden's depth PNGs on an AVX-512 machine), and a seed must give the same dataset on
    // every machine (docs/performance.md: about 9 % fewer frames/s where AVX-512 exists).
    impl_->device = rtcNewDevice("max_isa=avx2");
    if (impl_->device == nullptr) ThrowIo("Embree could not create a device");
    impl_->device_owner.reset(impl_->device);
    rtcSetDeviceErrorFunction(impl_->device, OnEmbreeError, &impl_->last_error);
}

RayCaster::~RayCaster() {
    if (impl_->top) rtcReleaseScene(impl_->top);
}

void RayCaster::Prepare(const scene::Asset& asset) { impl_->AssetScene(asset); }

void RayCaster::Begin(const scene::FrameDescription& frame, cv::Mat& instance_ids, cv::Mat& depth_m, std::vector<cv::Mat>* lit,
                      cv::Mat* normals, bool translucency) {
    Impl& r = *impl_;
    r.blas.EndFrame();  // releases the BVHs that the previous frame did not use
    if (r.top) rtcReleaseScene(r.top);
    r.top = rtcNewScene(r.device);
    const Eigen::Isometry3d camera_from_world = frame.world_from_camera.inverse();
    for (size_t i = 0; i < frame.instances.size(); ++i) {
        const scene::Instance& inst = frame.instances[i];
        RTCGeometry g = rtcNewGeometry(r.device, RTC_GEOMETRY_TYPE_INSTANCE);
        rtcSetGeometryInstancedScene(g, r.AssetScene(*inst.asset));
        // Shadow rays ask for casters only: the ground receives shadows and casts none.
        rtcSetGeometryMask(g, inst.category == scene::Category::kGround ? kGroundMask : kCasterMask);
        const Eigen::Matrix<float, 3, 4> camera_from_object = (camera_from_world * inst.world_from_object).matrix().topRows<3>().cast<float>();
        rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, camera_from_object.data());
        rtcCommitGeometry(g);
        rtcAttachGeometryByID(r.top, g, static_cast<unsigned>(i));
        rtcReleaseGeometry(g);
    }
    r.Commit(r.top);
    r.Check("building the scene's top-level BVH");

    const scene::CameraIntrinsics& k = frame.camera;
    instance_ids.create(k.height, k.width, CV_16U);
    depth_m.create(k.height, k.width, CV_32F);
    Job& job = r.job;
    job.frame = &frame;
    job.instance_ids = &instance_ids;
    job.depth_m = &depth_m;
    job.normals = normals;
    job.camera_from_object.clear();
    const bool occlusion = lit && frame.quality.occlusion_rays > 0;
    const bool translucent = lit && translucency && scene::AnyTranslucent(frame);
    if (normals) normals->create(k.height, k.width, CV_32FC3);
    if (normals || occlusion || translucent) {
        for (const scene::Instance& inst : frame.instances) {
            job.camera_from_object.push_back((camera_from_world.linear() * inst.world_from_object.linear()).cast<float>());
        }
    }
    job.translucency.clear();
    if (translucent) {
        for (const scene::Instance& inst : frame.instances) job.translucency.push_back(inst.material.translucency);
    }
    job.lights.clear();
    if (lit) {
        // The lights the lighting pass shades.
        const auto lights = std::span(frame.lights).first(std::min<size_t>(scene::kMaxLights, frame.lights.size()));
        const auto shadowed = std::count_if(lights.begin(), lights.end(), [](const scene::Light& l) { return l.shadows; });
        lit->resize(shadowed + (translucent ? 1 : 0) + (occlusion ? 1 : 0));  // once: the jobs keep pointers into it
        for (const scene::Light& light : lights) {
            if (!light.shadows) continue;
            cv::Mat& mask = (*lit)[job.lights.size()];
            mask.create(k.height, k.width, CV_8U);
            job.lights.push_back({light.directional,
                                  light.directional ? Eigen::Vector3f((camera_from_world.linear() * -light.direction_world.normalized()).cast<float>())
                                                    : Eigen::Vector3f((camera_from_world * light.position_world).cast<float>()),
                                  &mask});
        }
    }
    job.translucency_mask = nullptr;
    if (translucent) {
        (*lit)[job.lights.size()].create(k.height, k.width, CV_8U);
        job.translucency_mask = &(*lit)[job.lights.size()];
    }
    job.occlusion = nullptr;
    if (occlusion) {
        lit->back().create(k.height, k.width, CV_8U);
        job.occlusion = &lit->back();
    }
    job.next_band = 0;
}

void RayCaster::CastRows() {
    Impl& r = *impl_;
    const Job& job = r.job;
    const scene::CameraIntrinsics& k = job.frame->camera;
    RTCIntersectContext context, shadow_context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    rtcInitIntersectContext(&shadow_context);
    alignas(64) RTCRayHit16 rh;
    alignas(64) RTCRay16 shadow;
    alignas(64) int valid[16];
    alignas(64) int hit[16];
    alignas(64) int opaque[16];  // hit lanes whose shadow rays are occlusion tests
    int flesh[16];  // hit lanes of a translucent instance (ThroughFlesh)
    float through[16];
    for (int y0; (y0 = kBand * r.job.next_band.fetch_add(1)) < k.height;) {
        const int y1 = std::min(k.height, y0 + kBand);
        for (int ty = y0; ty < y1; ty += kTileH) {
            for (int tx = 0; tx < k.width; tx += kTileW) {
                CameraRays(k, tx, ty, k.width, y1, Eigen::Vector3f::Zero(), Eigen::Matrix3f::Identity(), rh.ray, valid);
                std::fill_n(rh.hit.geomID, 16, RTC_INVALID_GEOMETRY_ID);
                std::fill_n(rh.hit.instID[0], 16, RTC_INVALID_GEOMETRY_ID);
                rtcIntersect16(valid, r.top, &context, &rh);
                bool any_hit = false, any_flesh = false;
                // Where each ray hit, set back towards the camera by 1e-4 of its depth so that a
                // shadow ray from there does not hit the surface it leaves.
                Eigen::Vector3f surface[16];
                for (int i = 0; i < 16; ++i) {
                    hit[i] = valid[i] && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID ? -1 : 0;
                    any_hit |= hit[i] != 0;
                    const float back = hit[i] ? (1.0f - 1e-4f) * rh.ray.tfar[i] : 0.0f;
                    surface[i] = back * Eigen::Vector3f(rh.ray.dir_x[i], rh.ray.dir_y[i], rh.ray.dir_z[i]);
                    const float translucency = hit[i] && job.translucency_mask ? std::clamp(job.translucency[rh.hit.instID[0][i]], 0.0f, 1.0f) : 0.0f;
                    flesh[i] = translucency > 0 ? -1 : 0;
                    opaque[i] = hit[i] && !flesh[i] ? -1 : 0;
                    any_flesh |= flesh[i] != 0;
                    if (!valid[i]) continue;
                    const int x = tx + i % kTileW, y = ty + i / kTileW;
                    job.instance_ids->at<uint16_t>(y, x) = hit[i] ? job.frame->instances[rh.hit.instID[0][i]].instance_id : 0;
                    job.depth_m->at<float>(y, x) = hit[i] ? rh.ray.tfar[i] : 0.0f;
                    if (job.normals) job.normals->at<cv::Vec3f>(y, x) = hit[i] ? ShadingNormal(job, rh, i) : cv::Vec3f(0, 0, 0);
                    if (job.translucency_mask) job.translucency_mask->at<uint8_t>(y, x) = static_cast<uint8_t>(std::lround(255 * translucency));
                }
                for (const ShadowedLight& light : job.lights) {
                    if (any_hit) {
                        for (int i = 0; i < 16; ++i) {
                            // A point light's ray ends at the light (t = 1).
                            if (light.directional) SetRay(shadow, i, surface[i], light.vector, std::numeric_limits<float>::infinity(), kCasterMask);
                            else SetRay(shadow, i, surface[i], light.vector - surface[i], 1.0f, kCasterMask);
                        }
                        rtcOccluded16(any_flesh ? opaque : hit, r.top, &shadow_context, &shadow);
                    }
                    if (any_flesh) ThroughFlesh(r.top, job, rh, flesh, surface, light, through);
                    for (int i = 0; i < 16; ++i) {
                        if (!valid[i]) continue;
                        uint8_t& lit = light.mask->at<uint8_t>(ty + i / kTileW, tx + i % kTileW);
                        // Embree sets tfar = -inf on an occluded ray.
                        lit = hit[i] && shadow.tfar[i] < 0 ? 0 : 255;
                        if (any_flesh && flesh[i]) lit = static_cast<uint8_t>(std::lround(255 * through[i]));
                    }
                }
                if (job.occlusion) CastOcclusion(r.top, job, rh, hit, surface, tx, ty, valid);
            }
        }
    }
}

void RayCaster::BeginSubpixels(const std::vector<cv::Point>& pixels, int n, std::vector<SubpixelHit>& hits) {
    Job& job = impl_->job;
    hits.assign(pixels.size() * n * n, {});
    job.subpixel_pixels = &pixels;
    job.subpixels_per_side = n;
    job.subpixel_hits = &hits;
    job.next_packet = 0;
}

void RayCaster::CastSubpixels() {
    Impl& r = *impl_;
    Job& job = r.job;
    const scene::CameraIntrinsics& k = job.frame->camera;
    const int n = job.subpixels_per_side;
    const size_t per_pixel = static_cast<size_t>(n) * n;
    std::vector<SubpixelHit>& out = *job.subpixel_hits;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    for (size_t first; (first = 16 * job.next_packet.fetch_add(1)) < out.size();) {
        for (int i = 0; i < 16; ++i) {
            const size_t j = first + i;
            valid[i] = j < out.size() ? -1 : 0;
            const cv::Point2f s = valid[i] ? SubpixelPosition((*job.subpixel_pixels)[j / per_pixel], static_cast<int>(j % per_pixel), n) : cv::Point2f(0, 0);
            SetRay(rh.ray, i, Eigen::Vector3f::Zero(), PixelDirection(k, s.x, s.y), std::numeric_limits<float>::infinity(), 0xFFFFFFFF);
        }
        std::fill_n(rh.hit.geomID, 16, RTC_INVALID_GEOMETRY_ID);
        std::fill_n(rh.hit.instID[0], 16, RTC_INVALID_GEOMETRY_ID);
        rtcIntersect16(valid, r.top, &context, &rh);
        for (int i = 0; i < 16 && first + i < out.size(); ++i) {
            if (rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID) out[first + i] = {job.frame->instances[rh.hit.instID[0][i]].instance_id, rh.ray.tfar[i]};
        }
    }
}

void FilterOcclusion(cv::Mat& occlusion, const cv::Mat& instance_ids, const cv::Mat& depth_m, int rays) {
    BERRYSYNTH_CHECK(occlusion.type() == CV_8U && instance_ids.type() == CV_16U && depth_m.type() == CV_32F && rays > 0);
    // About 100 rays in the window: 5x5 pixels from 4 rays a pixel up, 7x7 from 2 or 3, 9x9 from 1.
    const int radius = std::max(2, static_cast<int>(std::ceil(4 / std::sqrt(static_cast<double>(rays)))));
    constexpr float kDepthTolerance = 0.05f;  // relative: the same surface, not one behind it
    // Horizontally, then vertically: neighbours of the same instance and depth; rows on OpenCV's
    // threads.
    for (const auto& [dx, dy] : {std::pair(1, 0), std::pair(0, 1)}) {
        const cv::Mat source = occlusion.clone();
        cv::parallel_for_(cv::Range(0, source.rows), [&, dx = dx, dy = dy](const cv::Range& rows) {
            std::vector<int> sum(source.cols), count(source.cols);
            for (int y = rows.start; y < rows.end; ++y) {
                const uint16_t* id = instance_ids.ptr<uint16_t>(y);
                const float* z = depth_m.ptr<float>(y);
                std::fill(sum.begin(), sum.end(), 0);
                std::fill(count.begin(), count.end(), 0);
                for (int d = -radius; d <= radius; ++d) {
                    const int v = y + d * dy, shift = d * dx;
                    if (v < 0 || v >= source.rows) continue;
                    const uint16_t* other_id = instance_ids.ptr<uint16_t>(v) + shift;
                    const float* other_z = depth_m.ptr<float>(v) + shift;
                    const uint8_t* other = source.ptr<uint8_t>(v) + shift;
                    for (int x = std::max(0, -shift); x < std::min(source.cols, source.cols - shift); ++x) {
                        if (other_id[x] != id[x] || std::abs(other_z[x] - z[x]) > kDepthTolerance * z[x]) continue;
                        sum[x] += other[x];
                        ++count[x];
                    }
                }
                uint8_t* out = occlusion.ptr<uint8_t>(y);
                for (int x = 0; x < source.cols; ++x) out[x] = static_cast<uint8_t>((sum[x] + count[x] / 2) / count[x]);
            }
        });
    }
}

void RayCaster::Cast(const scene::FrameDescription& frame, cv::Mat& instance_ids, cv::Mat& depth_m, int threads) {
    Begin(frame, instance_ids, depth_m, nullptr);
    std::vector<std::thread> helpers;
    for (int t = 1; t < (threads > 0 ? threads : impl_->threads); ++t) helpers.emplace_back([this] { CastRows(); });
    CastRows();
    for (std::thread& h : helpers) h.join();
    impl_->Check("casting rays");
}

std::vector<std::pair<uint16_t, double>> RayCaster::FirstHits(const scene::FrameDescription& frame,
                                                                 const std::vector<Eigen::Vector3d>& directions) {
    Impl& r = *impl_;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    std::vector<std::pair<uint16_t, double>> out;
    for (const Eigen::Vector3d& d : directions) {
        RTCRayHit rh{};
        rh.ray.dir_x = static_cast<float>(d.x());
        rh.ray.dir_y = static_cast<float>(d.y());
        rh.ray.dir_z = static_cast<float>(d.z());
        rh.ray.tfar = std::numeric_limits<float>::infinity();
        rh.ray.mask = ~0u;
        rh.hit.geomID = rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(r.top, &context, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) out.emplace_back(0, 0.0);
        else out.emplace_back(frame.instances[rh.hit.instID[0]].instance_id, rh.ray.tfar);
    }
    r.Check("casting keypoint rays");
    return out;
}

std::vector<Silhouette> RayCaster::Silhouettes(const scene::FrameDescription& frame) {
    Impl& r = *impl_;
    const scene::CameraIntrinsics& k = frame.camera;
    const Eigen::Isometry3d camera_from_world = frame.world_from_camera.inverse();
    std::vector<Silhouette> out;
    for (const scene::Instance& inst : frame.instances) {
        if (!scene::Annotated(inst.category)) continue;
        Silhouette s;
        s.instance_id = inst.instance_id;
        const Eigen::Isometry3d camera_from_object = camera_from_world * inst.world_from_object;
        const Eigen::Isometry3d object_from_camera = camera_from_object.inverse();
        // Only pixels inside the projected bounding box can see the fruit.
        const scene::Bounds b = scene::ComputeBounds(inst.asset->mesh);
        int x0 = 0, y0 = 0, x1 = k.width - 1, y1 = k.height - 1;
        bool behind = false;
        double u_min = 1e30, v_min = 1e30, u_max = -1e30, v_max = -1e30;
        for (int c = 0; c < 8; ++c) {
            const Eigen::Vector3d corner((c & 1 ? b.max : b.min).x(), (c & 2 ? b.max : b.min).y(), (c & 4 ? b.max : b.min).z());
            const Eigen::Vector3d p = camera_from_object * corner;
            if (p.z() <= 1e-6) {
                behind = true;
                break;
            }
            const double u = k.fx * p.x() / p.z() + k.cx, v = k.fy * p.y() / p.z() + k.cy;
            u_min = std::min(u_min, u), u_max = std::max(u_max, u);
            v_min = std::min(v_min, v), v_max = std::max(v_max, v);
        }
        if (!behind) {
            x0 = std::max(x0, static_cast<int>(std::floor(u_min)));
            y0 = std::max(y0, static_cast<int>(std::floor(v_min)));
            x1 = std::min(x1, static_cast<int>(std::ceil(u_max)));
            y1 = std::min(y1, static_cast<int>(std::ceil(v_max)));
        }
        RTCScene object_scene = r.AssetScene(*inst.asset);
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        const Eigen::Vector3f origin = object_from_camera.translation().cast<float>();
        const Eigen::Matrix3f rotation = object_from_camera.linear().cast<float>();
        int bx0 = k.width, by0 = k.height, bx1 = -1, by1 = -1;
        cv::Mat region = cv::Mat::zeros(std::max(0, y1 - y0 + 1), std::max(0, x1 - x0 + 1), CV_8U);
        alignas(64) RTCRay16 ray;
        alignas(64) int valid[16];
        for (int ty = y0; ty <= y1; ty += kTileH) {
            for (int tx = x0; tx <= x1; tx += kTileW) {
                CameraRays(k, tx, ty, x1 + 1, y1 + 1, origin, rotation, ray, valid);
                rtcOccluded16(valid, object_scene, &context, &ray);
                for (int i = 0; i < 16; ++i) {
                    if (!valid[i] || ray.tfar[i] >= 0) continue;  // Embree sets tfar = -inf on a hit
                    const int x = tx + i % kTileW, y = ty + i / kTileW;
                    ++s.pixel_count;
                    region.at<uint8_t>(y - y0, x - x0) = 1;
                    bx0 = std::min(bx0, x), by0 = std::min(by0, y), bx1 = std::max(bx1, x), by1 = std::max(by1, y);
                }
            }
        }
        if (s.pixel_count > 0) {
            s.bbox = cv::Rect(bx0, by0, bx1 - bx0 + 1, by1 - by0 + 1);
            s.mask = region(s.bbox - cv::Point(x0, y0)).clone();
        }
        out.push_back(s);
    }
    r.Check("casting silhouettes");
    return out;
}

}  // namespace berrysynth::renderer
