#include "renderer/renderer.h"

#include <array>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "renderer/active_stereo.h"
#include "renderer/antialias.h"
#include "renderer/color_sensor.h"
#include "renderer/depth_align.h"
#include "renderer/distortion.h"
#include "renderer/gl_context.h"
#include "renderer/rasterizer.h"
#include "renderer/ray_caster.h"
#include "renderer/stereo_depth.h"
#include "scene/error.h"

namespace berrysynth::renderer {
namespace {

// Runs f and adds its wall-clock milliseconds to `ms`.
template <typename F>
void Timed(double& ms, F&& f) {
    const auto start = std::chrono::steady_clock::now();
    f();
    ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// Runs f; what it threw, or null.
template <typename F>
std::exception_ptr Caught(const F& f) {
    try {
        f();
        return nullptr;
    } catch (...) {
        return std::current_exception();
    }
}

}  // namespace

// A thread that runs one job at a time beside the calling thread.
class Worker {
public:
    Worker() : thread_([this] { Loop(); }) {}
    ~Worker() {
        {
            std::lock_guard lock(mutex_);
            stop_ = true;
        }
        changed_.notify_all();
        thread_.join();
    }

    // Runs `there` on the worker while `here` runs on this thread; returns when both are done
    // (never before `there`, which may use what `here` unwinds), rethrowing what either threw.
    template <typename Here>
    void Beside(std::function<void()> there, const Here& here) {
        {
            std::lock_guard lock(mutex_);
            job_ = std::move(there);
            done_ = false;
        }
        changed_.notify_all();
        const std::exception_ptr here_error = Caught(here);
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return done_; });
        const std::exception_ptr there_error = std::exchange(error_, nullptr);
        if (here_error) std::rethrow_exception(here_error);
        if (there_error) std::rethrow_exception(there_error);
    }

private:
    void Loop() {
        std::unique_lock lock(mutex_);
        for (;;) {
            changed_.wait(lock, [&] { return stop_ || job_; });
            if (stop_) return;
            const std::function<void()> job = std::exchange(job_, nullptr);
            lock.unlock();
            const std::exception_ptr error = Caught(job);
            lock.lock();
            error_ = error;
            done_ = true;
            changed_.notify_all();
        }
    }

    std::mutex mutex_;
    std::condition_variable changed_;
    std::function<void()> job_;
    bool done_ = true;
    bool stop_ = false;
    std::exception_ptr error_;
    std::thread thread_;  // last: started once the rest is set up
};

// llvmpipe gets a shading thread more than `threads` (the kernel shares the cores between
// threads, not processes); a frame's cast runs on the worker and on this thread once it has drawn
// the geometry (DrawAndCast). The extra shading thread, measured when the cast ran on the worker
// alone: foliage bench -n 100, three alternating pairs, 14.8-15.0 -> 15.5-15.7 frames/s (2
// threads); with the shared cast, 16.29-16.36 without it against 16.47-16.61 (two pairs).
Renderer::Renderer(int threads)
    : context_(std::make_unique<GlContext>(threads + 1)),
      rasterizer_(std::make_unique<Rasterizer>(*context_)),
      ray_caster_(std::make_unique<RayCaster>(threads)),
      worker_(std::make_unique<Worker>()) {}

Renderer::~Renderer() = default;

RenderedFrame Renderer::Render(const scene::FrameDescription& frame, RenderedFrame reuse) {
    BERRYSYNTH_CHECK(frame.camera.width > 0 && frame.camera.height > 0);
    RenderedFrame out = frame.camera.HasDistortion() ? RenderThroughLens(frame) : RenderPinhole(frame, std::move(reuse));
    // Defocus is the optics': before the stereo model replaces the ideal depth it needs, and
    // before the sensor's vignetting and noise.
    if (frame.color_sensor && frame.color_sensor->aperture_m > 0) {
        Timed(out.times.sensor_ms, [&] { ApplyDefocus(*frame.color_sensor, frame.camera, out.depth_m, out.color_bgr); });
    }
    if (frame.stereo_depth) Timed(out.times.sensor_ms, [&] { out.depth_m = MeasureStereoDepth(frame, out); });
    if (frame.color_sensor) {
        Timed(out.times.sensor_ms, [&] { ApplyColorSensor(*frame.color_sensor, frame.camera, frame.seed, out.color_bgr); });
    }
    return out;
}

void Renderer::Prepare(const std::vector<std::shared_ptr<const scene::Asset>>& assets) {
    worker_->Beside([&] { for (const auto& a : assets) ray_caster_->Prepare(*a); },
                    [&] { for (const auto& a : assets) rasterizer_->Prepare(*a); });
}

std::vector<std::vector<KeypointHit>> Renderer::CastKeypoints(const scene::FrameDescription& frame) {
    // Beside the keypoint's own ray, four rays that pass kKeypointBundleM from the point, and the
    // hit of the five that lies nearest the point stands for it: a ray aimed exactly at a mesh
    // vertex (a stem or tip is one) or grazing a silhouette can slip through in floating point.
    constexpr int kBundle = 5;
    constexpr double kKeypointBundleM = 2e-5;
    const Eigen::Isometry3d camera_from_world = frame.world_from_camera.inverse();
    std::vector<std::vector<KeypointHit>> out;
    std::vector<Eigen::Vector3d> directions;
    for (const scene::Instance& inst : frame.instances) {
        if (!scene::Annotated(inst.category)) continue;
        const Eigen::Isometry3d camera_from_object = camera_from_world * inst.world_from_object;
        const std::vector<Eigen::Vector3f> points = scene::ModelKeypoints(inst);
        std::vector<KeypointHit>& hits = out.emplace_back(points.size());
        for (size_t k = 0; k < points.size(); ++k) {
            const Eigen::Vector3d p = camera_from_object * points[k].cast<double>();
            const auto uv = frame.camera.Project(p);
            if (!uv || !frame.camera.InImage(*uv)) continue;  // flag 0: no ray
            // The ray from the camera centre towards the point: for a central camera the ray of
            // the point's pixel through the lens, without Unproject's iterative rounding.
            const Eigen::Vector3d d = p.normalized();
            hits[k].point_m = p.dot(d);
            const Eigen::Vector3d a = d.unitOrthogonal(), b = d.cross(a);
            const Eigen::Vector3d at = hits[k].point_m * d;
            directions.push_back(d);
            for (const Eigen::Vector3d& side : {a, Eigen::Vector3d(-a), b, Eigen::Vector3d(-b)}) {
                directions.push_back((at + kKeypointBundleM * side).normalized());
            }
        }
    }
    const auto first = ray_caster_->FirstHits(frame, directions);
    size_t next = 0;
    for (std::vector<KeypointHit>& hits : out) {
        for (KeypointHit& h : hits) {
            if (h.point_m == 0) continue;
            double nearest = INFINITY;
            for (int i = 0; i < kBundle; ++i, ++next) {
                const auto& [id, hit_m] = first[next];
                if (id == 0 || std::abs(hit_m - h.point_m) >= nearest) continue;
                nearest = std::abs(hit_m - h.point_m);
                std::tie(h.instance_id, h.hit_m) = std::tie(id, hit_m);
            }
        }
    }
    return out;
}

RenderedFrame Renderer::RenderPinhole(const scene::FrameDescription& frame, RenderedFrame reuse) {
    return DrawAndCast(frame, [&](RenderedFrame& out) {
        out.keypoint_hits = CastKeypoints(frame);
        out.silhouettes = ray_caster_->Silhouettes(frame);
    }, std::move(reuse));
}

RenderedFrame Renderer::RenderThroughLens(const scene::FrameDescription& frame) {
    double lens_ms = 0;
    Timed(lens_ms, [&] {
        const auto same_lens = [](const scene::CameraIntrinsics& a, const scene::CameraIntrinsics& b) {
            return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy && a.cx == b.cx &&
                   a.cy == b.cy && a.distortion == b.distortion && a.coeffs == b.coeffs;
        };
        if (!lens_ || !same_lens(lens_->distorted(), frame.camera)) {
            lens_ = std::make_unique<DistortionResampler>(frame.camera);
        }
    });
    scene::FrameDescription pinhole_frame = frame;
    pinhole_frame.camera = lens_->pinhole();
    // The keypoints' rays need the whole scene's cast: before the silhouettes, which cast each
    // instance alone; they project with the lens (`frame`), their rays are the same.
    RenderedFrame pinhole = DrawAndCast(pinhole_frame, [&](RenderedFrame& o) {
        o.keypoint_hits = CastKeypoints(frame);
        o.silhouettes = lens_->Silhouettes(*ray_caster_, pinhole_frame);
    });
    RenderedFrame out;
    Timed(lens_ms, [&] { out = lens_->Apply(pinhole); });
    out.silhouettes = std::move(pinhole.silhouettes);
    out.keypoint_hits = std::move(pinhole.keypoint_hits);
    out.times = pinhole.times;
    out.times.sensor_ms += lens_ms;
    return out;
}

RenderedFrame Renderer::DrawAndCast(const scene::FrameDescription& frame,
                                    const std::function<void(RenderedFrame&)>& labels, RenderedFrame reuse) {
    RenderedFrame out = std::move(reuse);
    out.silhouettes.clear();
    out.keypoint_hits.clear();
    out.times = {};
    StageTimes& t = out.times;
    // The ray cast runs beside the raster: llvmpipe shades on its own threads but transforms and
    // bins every triangle on this one, and the cast fills the core that leaves idle; this thread
    // joins the cast when it has drawn the geometry. The lighting pass needs the cast's shadow
    // masks.
    Timed(t.bvh_ms, [&] { ray_caster_->Begin(frame, out.instance_ids, out.depth_m, &lit_, nullptr, true); });
    worker_->Beside([&] { Timed(t.ray_cast_ms, [&] { ray_caster_->CastRows(); }); },
                    [&] {
                        Timed(t.raster_ms, [&] { rasterizer_->DrawGeometry(frame); });
                        ray_caster_->CastRows();
                    });
    if (frame.quality.occlusion_rays > 0) Timed(t.ray_cast_ms, [&] { FilterOcclusion(lit_.back(), out.instance_ids, out.depth_m, frame.quality.occlusion_rays); });
    // Anti-aliasing's subpixel rays beside the lighting pass, this thread joining them when it has
    // shaded; their colours resolved after both.
    const int antialias = frame.quality.antialias;
    std::vector<cv::Point> edges;
    std::vector<SubpixelHit> subpixels;
    if (antialias > 1) {
        Timed(t.ray_cast_ms, [&] {
            edges = EdgePixels(out.instance_ids, out.depth_m);
            ray_caster_->BeginSubpixels(edges, antialias, subpixels);
        });
    }
    worker_->Beside(
        [&] {
            if (antialias > 1) Timed(t.ray_cast_ms, [&] { ray_caster_->CastSubpixels(); });
            if (labels) Timed(t.silhouettes_ms, [&] { labels(out); });
        },
        [&] {
            Timed(t.raster_ms, [&] { rasterizer_->Shade(frame, lit_, out.color_bgr, out.raster_depth_m); });
            if (antialias > 1) ray_caster_->CastSubpixels();
        });
    if (antialias > 1) Timed(t.raster_ms, [&] { ResolveCoverage(out.color_bgr, out.raster_depth_m, out.instance_ids, edges, antialias, subpixels); });
    return out;
}

void Renderer::CastBeside(const scene::FrameDescription& frame, cv::Mat& instance_ids, cv::Mat& depth_m) {
    ray_caster_->Begin(frame, instance_ids, depth_m, nullptr);
    worker_->Beside([&] { ray_caster_->CastRows(); }, [&] { ray_caster_->CastRows(); });
}

cv::Mat Renderer::MeasureStereoDepth(const scene::FrameDescription& frame, RenderedFrame& out) {
    const scene::FrameDescription::StereoDepth& s = *frame.stereo_depth;
    BERRYSYNTH_CHECK(!s.stream.HasDistortion());  // rectified, as every D4xx depth stream
    const Eigen::Isometry3d color_from_depth = s.camera.ColorFromDepth();
    scene::FrameDescription depth_frame = frame;
    depth_frame.camera = s.stream;
    depth_frame.world_from_camera = frame.world_from_camera * color_from_depth;
    depth_frame.stereo_depth.reset();
    depth_frame.quality = {};  // the depth imagers see no colour
    if (s.active) {
        const cv::Mat measured = MeasureActiveStereo(depth_frame, s, frame.seed, out);
        if (s.alignment == scene::DepthAlignment::kDepth) return measured;
        return AlignDepthToColor(measured, s.stream, frame.camera, color_from_depth);
    }
    // The model needs the left imager's depth and a brightness, not a shaded image of its view:
    // a ray cast, and the colour camera's image looked up at each depth pixel's surface point
    // (dark and specular dropout, renderer/stereo_depth.h), the exposure divided out (the IR
    // imager has its own).
    cv::Mat ids, left_depth_m;
    CastBeside(depth_frame, ids, left_depth_m);
    const Eigen::Vector3f gain = frame.color_sensor ? frame.color_sensor->gain_rgb : Eigen::Vector3f::Ones();
    const cv::Mat seen = ColorAtDepth(left_depth_m, s.stream, out.color_bgr, frame.camera, color_from_depth, gain);
    const StereoDepthParams params = StereoDepthParams::ForFrame(s);
    const cv::Mat measured = ApplyStereoDepthModel({left_depth_m, seen}, params, frame.seed).depth_m;
    if (s.alignment == scene::DepthAlignment::kDepth) return measured;
    return AlignDepthToColor(measured, s.stream, frame.camera, color_from_depth);
}

cv::Mat Renderer::MeasureActiveStereo(const scene::FrameDescription& depth_frame,
                                      const scene::FrameDescription::StereoDepth& s, uint64_t seed, RenderedFrame& out) {
    const scene::StereoModel& m = s.model;
    const int64_t pattern_seed = static_cast<int64_t>(std::floor(m.pattern_seed));
    if (!pattern_ || pattern_->seed != pattern_seed || pattern_->hfov_deg != s.camera.projector_hfov_deg ||
        pattern_->vfov_deg != s.camera.projector_vfov_deg || pattern_->dots != s.camera.projector_dots) {
        pattern_ = std::make_unique<DotPattern>(MakeDotPattern(s.camera, pattern_seed));
    }
    constexpr double kDegree = 3.14159265358979323846 / 180;
    Eigen::Isometry3d depth_from_emitter = Eigen::Isometry3d::Identity();
    depth_from_emitter.linear() = (Eigen::AngleAxisd(m.emitter_tilt_y_deg * kDegree, Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(m.emitter_tilt_x_deg * kDegree, Eigen::Vector3d::UnitX()))
                                      .toRotationMatrix();
    depth_from_emitter.translation() = s.camera.projector_in_depth_m + Eigen::Vector3d(m.emitter_offset_x_m, m.emitter_offset_y_m, 0);
    // The two imagers' frames, the emitter lighting each as a point light with shadow rays.
    const Eigen::Isometry3d depth_from_right = s.camera.DepthFromRightImager();
    scene::Light emitter_light;
    emitter_light.directional = false;
    emitter_light.position_world = depth_frame.world_from_camera * depth_from_emitter.translation();
    std::array<scene::FrameDescription, 2> imager = {depth_frame, depth_frame};
    imager[1].world_from_camera = depth_frame.world_from_camera * depth_from_right;
    std::array<Emitter, 2> emitter;
    std::array<IrSurface, 2> view;
    for (int i = 0; i < 2; ++i) {
        imager[i].lights.insert(imager[i].lights.begin(), emitter_light);
        const Eigen::Isometry3d imager_from_emitter = (i == 0 ? Eigen::Isometry3d::Identity() : depth_from_right.inverse()) * depth_from_emitter;
        emitter[i] = {imager_from_emitter.translation(), imager_from_emitter.linear(), m.emitter_power};
        ray_caster_->Begin(imager[i], view[i].instance_ids, view[i].depth_m, &view[i].lit, &view[i].normals);
        worker_->Beside([&] { ray_caster_->CastRows(); }, [&] { ray_caster_->CastRows(); });
    }
    std::vector<double> reflectance;
    for (const scene::Instance& inst : depth_frame.instances) reflectance.push_back(IrReflectance(inst));
    std::array<cv::Mat, 2> radiance;
    const auto shade = [&](int i) { radiance[i] = ShadeIr(view[i], imager[i], emitter[i], *pattern_, reflectance, m.speckle_contrast, seed, i); };
    worker_->Beside([&] { shade(1); }, [&] { shade(0); });
    const double gain = IrExposureGain(radiance[0], m);
    std::array<cv::Mat, 2> ir;
    const auto expose = [&](int i) { ir[i] = ExposeIr(radiance[i], gain, m, seed, i); };
    worker_->Beside([&] { expose(1); }, [&] { expose(0); });
    if (s.ir_images) {
        out.ir_left = ir[0];
        out.ir_right = ir[1];
    }
    return MatchIrPair({ir[0], ir[1]}, StereoDepthParams::ForFrame(s)).depth_m;
}

}  // namespace berrysynth::renderer
