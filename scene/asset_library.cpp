#include "scene/asset_library.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <numbers>

#include "scene/mesh_loader.h"
#include "scene/procedural/flower.h"
#include "scene/procedural/ground.h"
#include "scene/rng.h"

namespace berrysynth::scene {
namespace {

// Salts the spec's seed for the flower variants' shapes.
constexpr uint64_t kFlowerAssetSalt = 0x666c6f7765727673ULL;  // "flowervs"

// Coarse enough to stay small (a plant fills ~40k cells), fine enough that a berry can sit
// in the gaps between leaves.
constexpr float kOccupancyCell_m = 0.005f;

// The ground plane; with its procedural tile repeating every kGroundTileM, the colour divided
// by the tile's mean so that the material keeps its mean albedo.
Mesh GroundQuad(const BackgroundSpec& bg, const BackgroundSpec::GroundSurface& surface, uint64_t seed) {
    const float h = static_cast<float>(bg.ground_size_m / 2);
    Mesh m;
    m.positions = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
    m.normals.assign(4, Eigen::Vector3f::UnitZ());
    Eigen::Vector3f color = surface.color;
    if (bg.ground_texture) {
        GroundTile tile = MakeGroundTile(surface.kind, seed);
        color /= tile.mean_factor;
        m.texture = std::make_shared<const Texture>(std::move(tile.texture));
    }
    m.colors.assign(4, color);
    const float repeats = static_cast<float>(bg.ground_size_m / kGroundTileM);
    m.uvs = {{0, 0}, {repeats, 0}, {repeats, repeats}, {0, repeats}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    m.material = surface.material;
    return m;
}

void Transform(Mesh& mesh, const Eigen::Isometry3f& t) {
    for (Eigen::Vector3f& p : mesh.positions) p = t * p;
    for (Eigen::Vector3f& n : mesh.normals) n = t.linear() * n;
}

// A mesh file that is not fruit, in metres and Z-up: its spec's scale, then with up_axis: y a
// quarter turn about +X that takes +Y to +Z.
Eigen::Affine3f FileTransform(const SceneMeshFile& f) {
    Eigen::Affine3f t = Eigen::Affine3f::Identity();
    t.scale(static_cast<float>(f.scale));
    if (f.y_up) t.prerotate(Eigen::AngleAxisf(static_cast<float>(std::numbers::pi / 2), Eigen::Vector3f::UnitX()));
    return t;
}

// The triangles cut into n x n smaller ones, n enough for every edge to be shorter than
// `max_edge_m`: OccupancyGrid marks the cells of a triangle's corners, edge midpoints and centroid,
// which covers it only when it is smaller than a cell (a table top is two triangles).
Mesh Subdivided(const Mesh& mesh, float max_edge_m) {
    Mesh out;
    for (const Eigen::Vector3i& t : mesh.triangles) {
        const Eigen::Vector3f& a = mesh.positions[t[0]];
        const Eigen::Vector3f& b = mesh.positions[t[1]];
        const Eigen::Vector3f& c = mesh.positions[t[2]];
        const float longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
        const int n = std::max(1, static_cast<int>(std::ceil(longest / max_edge_m)));
        const auto at = [&](int i, int j) -> Eigen::Vector3f { return a + (b - a) * (float(i) / n) + (c - a) * (float(j) / n); };
        for (int i = 0; i < n; ++i) {
            for (int j = 0; i + j < n; ++j) {
                const int base = static_cast<int>(out.positions.size());
                out.positions.insert(out.positions.end(), {at(i, j), at(i + 1, j), at(i, j + 1)});
                out.triangles.emplace_back(base, base + 1, base + 2);
                if (i + j + 1 < n) {
                    out.positions.push_back(at(i + 1, j + 1));
                    out.triangles.emplace_back(base + 1, base + 3, base + 2);
                }
            }
        }
    }
    return out;
}

// At most this many cells in a scene mesh's occupancy box (one bit each): a greenhouse-sized
// file gets coarser cells than kSceneCell_m rather than gigabytes.
constexpr double kMaxSceneCells = 1 << 27;
// Fine enough to keep a berry off a table top, coarse enough for a bench of metres.
constexpr float kSceneCell_m = 0.01f;

// The space that a mesh file's surface fills, for the placement test: cells of `cell_m`, or
// coarser where the mesh's box would need more than kMaxSceneCells of them.
std::shared_ptr<const OccupancyGrid> FileOccupancy(const Mesh& mesh, float cell_m) {
    const Eigen::Vector3f size = ComputeBounds(mesh).Size() + Eigen::Vector3f::Constant(2 * cell_m);
    const double volume = double(size.x()) * size.y() * size.z();
    const float cell = std::max(cell_m, static_cast<float>(std::cbrt(volume / kMaxSceneCells)));
    return std::make_shared<const OccupancyGrid>(Subdivided(mesh, cell), cell);
}

// A mesh file that is not fruit (foliage[].mesh, scene_meshes[].mesh; part `node` of it, or all
// of it), in metres and Z-up.
Asset FileAsset(const SceneMeshFile& f, int node, const std::string& name) {
    MeshFile file = LoadMesh(f.file, f.loc, node);
    const Eigen::Affine3f t = FileTransform(f);
    for (Eigen::Vector3f& p : file.mesh.positions) p = t * p;
    for (Eigen::Vector3f& n : file.mesh.normals) n = (t.linear() * n).normalized();
    Asset a;
    a.id = NextAssetId();
    a.name = name;
    a.mesh = std::move(file.mesh);
    return a;
}

uint64_t Mix(uint64_t h, std::initializer_list<double> fields) {
    for (double f : fields) {
        uint64_t bits;
        std::memcpy(&bits, &f, sizeof bits);
        h = SplitMix64(h ^ bits);
    }
    return h;
}

// Every field of the parameters, so equal berries share one cache entry and one name.
uint64_t HashParams(const StrawberryParams& p) {
    // calyx is mixed in only when false, so that the names of berries with a calyx stay those
    // they had before the field existed.
    return Mix(SplitMix64(p.seed ^ (p.calyx ? 0 : 0xca1c5ULL)),
               {static_cast<double>(p.shape), p.width_m, p.length_to_width, p.widest_point,
                p.tip_exponent, p.shoulder_exponent, p.shoulder_plateau, p.calyx_cavity,
                p.neck_band, p.ellipticity, p.lobe_amplitude, p.bend, p.noise_amplitude,
                static_cast<double>(p.achene_count), static_cast<double>(p.achene_insertion),
                static_cast<double>(p.sepal_count), static_cast<double>(p.sepal_attitude),
                p.calyx_ratio, p.ripeness, p.peduncle_length_m, p.peduncle_radius_m, p.lod,
                p.roughness, p.specular, p.notch, p.shoulder_tilt, p.tip_offset, p.hue_deg,
                p.saturation, p.value, p.achene_darkening});
}

// The fields that the sampler sets (SamplePlant); the others keep DefaultPlant's.
uint64_t HashParams(const PlantParams& p) {
    const LeafParams& l = p.leaf;
    // "plant": never equal to a berry's hash.
    return Mix(SplitMix64(p.seed ^ 0x706c616e74ull),
               {static_cast<double>(p.leaf_count), l.leaflet_length_m, p.lod,
                static_cast<double>(p.leaves), static_cast<double>(p.truss_count),
                p.min_petiole_length_m, p.max_petiole_length_m, p.leaf_variation, l.width_ratio,
                static_cast<double>(l.teeth_per_side), l.tooth_depth_ratio, l.lateral_asymmetry,
                l.midrib_fold_deg, l.droop_rad, l.color_variation, l.yellowing, l.cupping,
                l.senescence, l.hue_deg, l.value, l.stipules ? 1.0 : 0.0});
}

}  // namespace

template <typename T>
std::optional<T> AssetLibrary::Cache<T>::Find(uint64_t hash) {
    for (auto it = entries.begin(); it != entries.end(); ++it) {
        if (it->first != hash) continue;
        entries.splice(entries.begin(), entries, it);
        return it->second;
    }
    return std::nullopt;
}

template <typename T>
void AssetLibrary::Cache<T>::Add(uint64_t hash, T value) {
    entries.emplace_front(hash, std::move(value));
    if (entries.size() > capacity) entries.pop_back();
}

uint32_t NextAssetId() {
    static std::atomic<uint32_t> next{1};
    return next++;
}

Eigen::Isometry3f FruitModelFromMesh(const Mesh& mesh, const Eigen::Vector3f& stem, const Eigen::Vector3f& tip) {
    // Rows: an orthonormal frame whose third axis is stem-to-tip, built in double by Gram-Schmidt.
    // (FromTwoVectors in float lost ~0.2 degrees for bent berries, whose axis is nearly opposite
    // to +Z: the validator caught stem_to_tip disagreeing with cam_R_m2c.)
    const Eigen::Vector3d z = (tip - stem).cast<double>().normalized();
    const Eigen::Vector3d helper = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d x = (helper - helper.dot(z) * z).normalized();
    Eigen::Matrix3d model_from_mesh;
    model_from_mesh.row(0) = x;
    model_from_mesh.row(1) = z.cross(x);
    model_from_mesh.row(2) = z;
    Eigen::Isometry3f t = Eigen::Isometry3f::Identity();
    t.linear() = model_from_mesh.cast<float>();
    Bounds b{t * mesh.positions[0], t * mesh.positions[0]};
    for (const Eigen::Vector3f& p : mesh.positions) {
        b.min = b.min.cwiseMin(t * p);
        b.max = b.max.cwiseMax(t * p);
    }
    t.pretranslate(-b.Centre());
    return t;
}

Asset MakeFruitAsset(Mesh mesh, const Eigen::Vector3f& stem, const Eigen::Vector3f& tip, std::string name) {
    const Eigen::Isometry3f model_from_mesh = FruitModelFromMesh(mesh, stem, tip);
    Transform(mesh, model_from_mesh);
    Asset a;
    a.id = NextAssetId();
    a.name = std::move(name);
    a.axis = FruitAxis{model_from_mesh * stem, model_from_mesh * tip};
    a.fruit.length_m = (tip - stem).norm();
    const Eigen::Vector3f size = ComputeBounds(mesh).Size();
    a.fruit.width_m = std::max(size.x(), size.y());
    a.extent = CoveringSpheres(mesh);
    a.mesh = std::move(mesh);
    return a;
}

AssetLibrary::AssetLibrary(const SceneSpec& spec) {
    // Room for every variant plus the unique instances of a few frames.
    berries_.capacity = plants_.capacity = 64;
    for (const FruitSpec& f : spec.fruit) berries_.capacity += f.procedural ? f.procedural->variants : 0;
    for (const FoliageSpec& f : spec.foliage) plants_.capacity += f.variants;
    // One load per distinct (file, scale, axis): demo specs repeat a mesh many times.
    std::map<std::string, std::shared_ptr<const Asset>> loaded;
    for (const FruitSpec& f : spec.fruit) {
        mesh_fruit_.emplace_back();
        for (const FruitMesh& m : f.meshes) {
            char key[512];
            if (m.axis) {
                std::snprintf(key, sizeof key, "|%.17g|%.17g,%.17g,%.17g|%.17g,%.17g,%.17g", m.scale, m.axis->stem.x(), m.axis->stem.y(),
                              m.axis->stem.z(), m.axis->tip.x(), m.axis->tip.y(), m.axis->tip.z());
            } else {
                std::snprintf(key, sizeof key, "|%.17g|file axis", m.scale);
            }
            auto& slot = loaded[m.file.string() + key];
            if (!slot) {
                MeshFile file = LoadMesh(m.file, m.loc);
                // The spec's axis overrides the file's nodes: it corrects a file without editing it.
                if (m.axis) {
                    file.stem = m.axis->stem.cast<float>();
                    file.tip = m.axis->tip.cast<float>();
                } else if (!file.stem) {
                    ThrowAt(m.loc, m.line + "mesh '" + m.file.string() + "' has no empty nodes named 'stem' and 'tip'; give the fruit axis as fruit[].stem and fruit[].tip" + (m.line.empty() ? "" : " or the library line's stem and tip") + " (berrysynth inspect suggests them)");
                }
                const float s = static_cast<float>(m.scale);
                for (Eigen::Vector3f& p : file.mesh.positions) p *= s;
                slot = std::make_shared<const Asset>(MakeFruitAsset(std::move(file.mesh), *file.stem * s, *file.tip * s, m.as_written));
            }
            mesh_fruit_.back().push_back(slot);
        }
    }
    for (const FoliageSpec& f : spec.foliage) {
        mesh_plants_.emplace_back();
        if (!f.mesh) continue;
        auto asset = std::make_shared<const Asset>(FileAsset(*f.mesh, -1, f.mesh->as_written));
        PlantAsset& plant = mesh_plants_.back().emplace();
        plant.occupied = FileOccupancy(asset->mesh, kOccupancyCell_m);
        for (const Eigen::Vector3d& q : f.truss_points) plant.truss_points.push_back(FileTransform(*f.mesh) * q.cast<float>());
        plant.mesh = std::move(asset);
    }
    for (const SceneMeshSpec& s : spec.scene_meshes) {
        const std::vector<std::string> nodes = s.separate_nodes ? MeshNodes(s.mesh.file, s.mesh.loc) : std::vector<std::string>{""};
        for (size_t k = 0; k < nodes.size(); ++k) {
            const std::string name = s.mesh.as_written + (s.separate_nodes ? "#" + nodes[k] : "");
            auto asset = std::make_shared<const Asset>(FileAsset(s.mesh, s.separate_nodes ? static_cast<int>(k) : -1, name));
            scene_meshes_.push_back({asset, FileOccupancy(asset->mesh, kSceneCell_m), s.world_from_mesh, s.category});
        }
    }
    if (std::any_of(spec.foliage.begin(), spec.foliage.end(),
                    [](const FoliageSpec& f) { return f.flowers.Highest() >= 0.5; })) {
        Rng rng(SplitMix64(spec.seed ^ kFlowerAssetSalt));
        for (int k = 0; k < kFlowerVariants; ++k) {
            FlowerParams params;
            params.diameter_m = rng.Uniform(0.022, 0.034);
            params.cupping = rng.Uniform(0.05, 0.25);
            params.seed = rng.NextU64();
            Asset flower;
            flower.id = NextAssetId();
            flower.name = "flower:" + std::to_string(k);
            flower.mesh = GenerateFlower(params);
            flower.extent = CoveringSpheres(flower.mesh);
            flowers_.push_back(std::make_shared<const Asset>(std::move(flower)));
        }
    }
    // One plane per surface a frame can draw, made once.
    for (const BackgroundSpec::GroundSurface& surface : spec.background.grounds) {
        Asset g;
        g.id = NextAssetId();
        g.name = "ground";
        g.mesh = GroundQuad(spec.background, surface, spec.seed);
        grounds_.emplace_back(surface.kind, std::make_shared<const Asset>(std::move(g)));
    }
}

ProceduralFruit AssetLibrary::Procedural(const StrawberryParams& params) const {
    const uint64_t hash = HashParams(params);
    {
        std::lock_guard lock(mutex_);
        if (auto hit = berries_.Find(hash)) return *hit;
    }
    Strawberry berry = GenerateStrawberry(params);
    char name[64];
    std::snprintf(name, sizeof name, "procedural:%016llx", static_cast<unsigned long long>(hash));
    const Eigen::Isometry3f model_from_mesh = FruitModelFromMesh(berry.fruit, berry.stem, berry.tip);
    ProceduralFruit out;
    Asset fruit = MakeFruitAsset(std::move(berry.fruit), berry.stem, berry.tip, name);
    fruit.fruit.labels = {{"shape", ShapeName(params.shape)}, {"ripeness", RipenessName(params.ripeness)},
                          {"achene_insertion", AcheneInsertionName(params.achene_insertion)},
                          {"sepal_attitude", SepalAttitudeName(params.sepal_attitude)},
                          {"seed", std::to_string(params.seed)}};
    // Every parameter that a spec may draw (docs/scene-spec.md's fruit[].procedural); width_m
    // is the measured extent, sepals included, so the drawn body width is body_width_m.
    fruit.fruit.numbers = {{"ripeness_value", params.ripeness},
                           {"length_to_width", params.length_to_width},
                           {"widest_point", params.widest_point},
                           {"bend", params.bend},
                           {"achene_count", static_cast<double>(params.achene_count)},
                           {"sepal_count", params.calyx ? static_cast<double>(params.sepal_count) : 0.0},
                           {"body_width_m", params.width_m},
                           {"tip_exponent", params.tip_exponent},
                           {"shoulder_exponent", params.shoulder_exponent},
                           {"shoulder_plateau", params.shoulder_plateau},
                           {"calyx_cavity", params.calyx_cavity},
                           {"neck_band", params.neck_band},
                           {"ellipticity", params.ellipticity},
                           {"lobe_amplitude", params.lobe_amplitude},
                           {"noise_amplitude", params.noise_amplitude},
                           {"calyx_ratio", params.calyx_ratio},
                           {"peduncle_length_m", params.peduncle_length_m},
                           {"peduncle_radius_m", params.peduncle_radius_m},
                           {"roughness", params.roughness},
                           {"specular", params.specular},
                           {"notch", params.notch},
                           {"shoulder_tilt", params.shoulder_tilt},
                           {"tip_offset", params.tip_offset},
                           {"hue_deg", params.hue_deg},
                           {"saturation", params.saturation},
                           {"value", params.value},
                           {"achene_darkening", params.achene_darkening},
                           {"lod", params.lod}};
    out.fruit = std::make_shared<const Asset>(std::move(fruit));
    if (!berry.peduncle.triangles.empty()) {
        Asset stalk;
        stalk.id = NextAssetId();
        stalk.name = std::string(name) + ":peduncle";
        stalk.mesh = std::move(berry.peduncle);
        Transform(stalk.mesh, model_from_mesh);
        for (const Eigen::Vector3f& c : berry.peduncle_centreline) stalk.centreline.push_back(model_from_mesh * c);
        stalk.extent = CoveringSpheres(stalk.mesh);
        out.peduncle = std::make_shared<const Asset>(std::move(stalk));
    }
    std::lock_guard lock(mutex_);
    berries_.Add(hash, out);
    return out;
}

PlantAsset AssetLibrary::Plant(const PlantParams& params) const {
    const uint64_t hash = HashParams(params);
    {
        std::lock_guard lock(mutex_);
        if (auto hit = plants_.Find(hash)) return *hit;
    }
    Asset whole;
    whole.id = NextAssetId();
    char name[64];
    std::snprintf(name, sizeof name, "plant:%016llx", static_cast<unsigned long long>(hash));
    whole.name = name;
    scene::Plant plant = GeneratePlant(params);
    whole.mesh = WholePlant(plant);
    // Fruit bodies are kept out of the leaves only: a truss's thin stems pass by the fruit it
    // holds closer than the grid's cells and the bodies' covering spheres resolve.
    PlantAsset out{nullptr, std::make_shared<const OccupancyGrid>(plant.leaves, kOccupancyCell_m), std::move(plant.truss_points)};
    out.mesh = std::make_shared<const Asset>(std::move(whole));
    std::lock_guard lock(mutex_);
    plants_.Add(hash, out);
    return out;
}

}  // namespace berrysynth::scene
