#include "scene/sampler.h"

#include <cmath>
#include <numbers>

namespace berrysynth::scene {
namespace {

Eigen::Vector3d SampleVec3(const Vec3Spec& v, Rng& rng) {
    const double x = v[0].Sample(rng);
    const double y = v[1].Sample(rng);
    return {x, y, v[2].Sample(rng)};
}

}  // namespace

Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                         const Eigen::Vector3d& up) {
    const Eigen::Vector3d z = (target - eye).normalized();
    Eigen::Vector3d x = z.cross(up);
    if (x.norm() < 1e-9) x = z.cross(Eigen::Vector3d::UnitX());  // looking along `up`
    x.normalize();
    Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
    world_from_camera.linear().col(0) = x;
    world_from_camera.linear().col(1) = z.cross(x);
    world_from_camera.linear().col(2) = z;
    world_from_camera.translation() = eye;
    return world_from_camera;
}

FrameDescription SampleFrame(const SceneSpec& spec, const AssetLibrary& assets, int64_t frame_index) {
    FrameDescription f;
    f.frame_index = frame_index;
    f.seed = FrameSeed(spec.seed, frame_index);
    Rng rng(f.seed);

    f.camera = spec.camera.intrinsics;
    const Eigen::Vector3d eye = SampleVec3(spec.camera.look_at.eye, rng);
    const Eigen::Vector3d target = SampleVec3(spec.camera.look_at.target, rng);
    if ((target - eye).norm() < 1e-6) {
        ThrowAt(spec.camera.look_at.loc, "camera.look_at: eye and target coincide; move the eye away from the target");
    }
    f.world_from_camera = LookAt(eye, target, spec.camera.look_at.up);

    f.background = spec.background.color;
    const double ambient = spec.ambient.intensity.Sample(rng);
    f.ambient_sky = spec.ambient.sky * static_cast<float>(ambient);
    f.ambient_ground = spec.ambient.ground * static_cast<float>(ambient);
    for (const LightSpec& ls : spec.lights) {
        Light l;
        l.directional = ls.type == LightSpec::Type::kDirectional;
        if (l.directional) {
            l.direction_world = SampleVec3(ls.direction, rng);
            if (l.direction_world.norm() < 1e-9) ThrowAt(ls.loc, "a light's direction must not be zero");
            l.direction_world.normalize();
        } else {
            l.position_world = SampleVec3(ls.position, rng);
        }
        l.radiance = ls.color * static_cast<float>(ls.intensity.Sample(rng));
        f.lights.push_back(l);
    }

    uint16_t next_id = 1;
    for (size_t i = 0; i < spec.fruit.size(); ++i) {
        const FruitSpec& fs = spec.fruit[i];
        Instance inst;
        inst.asset = assets.Fruit(i);
        const Eigen::Vector3d position = SampleVec3(fs.position, rng);
        Eigen::Vector3d direction = SampleVec3(fs.direction, rng);
        if (direction.norm() < 1e-9) ThrowAt(fs.loc, "fruit[].direction must not be zero");
        direction.normalize();
        const double spin = fs.spin_deg.Sample(rng) * std::numbers::pi / 180;
        // Model +Z goes to `direction`; the spin turns the fruit about its own axis first.
        const Eigen::Matrix3d r = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), direction).toRotationMatrix() *
                                  Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        inst.world_from_object.linear() = r;
        inst.world_from_object.translation() = position;
        inst.instance_id = next_id++;
        inst.category = Category::kFruit;
        f.instances.push_back(inst);
    }
    if (assets.Ground()) {
        Instance g;
        g.asset = assets.Ground();
        g.world_from_object.translation() = Eigen::Vector3d(0, 0, spec.background.ground_height_m);
        g.instance_id = next_id++;
        g.category = Category::kGround;
        f.instances.push_back(g);
    }
    return f;
}

}  // namespace berrysynth::scene
