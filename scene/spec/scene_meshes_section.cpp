// `scene_meshes`: mesh files placed once in the world (greenhouse gutters, tables, whole scene
// files), and the mesh keys they share with foliage[].mesh.
#include <iterator>
#include <numbers>

#include "scene/spec/spec_sections.h"

namespace berrysynth::scene {

std::filesystem::path ExistingFile(const SpecReader& r, const YAML::Node& named_at, const std::string& as_written,
                                   const std::string& what, const std::string& line) {
    const std::filesystem::path file = r.file().parent_path() / as_written;
    if (!std::filesystem::is_regular_file(file)) {
        r.Fail(named_at, line + what + " not found (looked for " + file.string() + "; paths are relative to the " +
                             (line.empty() ? "spec's" : "library's") + " folder)");
    }
    return file;
}

SceneMeshFile ReadMeshFile(const SpecReader& r, const SpecMap& m) {
    SceneMeshFile f;
    const YAML::Node named_at = m.Given("mesh");
    f.as_written = m.String("mesh");
    f.file = ExistingFile(r, named_at, f.as_written, "mesh file '" + f.as_written + "'");
    f.loc = r.Loc(named_at);
    f.scale = m.Number("scale");
    const std::string up = m.String("up_axis");
    if (up != "z" && up != "y") r.Fail(m.Given("up_axis"), m.Path("up_axis") + " must be z (the file's coordinates as they are) or y (its +Y turned into +Z)");
    f.y_up = up == "y";
    return f;
}

namespace {

constexpr const char* kCategoryNames[] = {"plant", "ground", "other"};
constexpr Category kCategories[] = {Category::kPlant, Category::kGround, Category::kOther};

SceneMeshSpec ReadSceneMesh(const SpecReader& r, const YAML::Node& node) {
    const SpecMap m(r, node, "scene_meshes[]");
    SceneMeshSpec s;
    s.loc = m.Loc();
    m.Required("mesh", "a scene mesh");
    s.mesh = ReadMeshFile(r, m);
    // Turned about world X, then Y, then Z (the rotation_deg convention of docs/scene-spec.md).
    const Eigen::Vector3d rad = m.Vector3("rotation_deg") * std::numbers::pi / 180;
    s.world_from_mesh.translation() = m.Vector3("position");
    s.world_from_mesh.linear() = (Eigen::AngleAxisd(rad.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rad.y(), Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(rad.x(), Eigen::Vector3d::UnitX()))
                                     .toRotationMatrix();
    const std::string category = m.String("category");
    bool known = false;
    for (size_t i = 0; i < std::size(kCategoryNames); ++i) {
        if (category == kCategoryNames[i]) {
            s.category = kCategories[i];
            known = true;
        }
    }
    if (!known) r.Fail(m.Given("category"), "scene_meshes[].category must be plant, ground or other (DATASET.md's categories of a mesh that is not fruit)");
    const std::string nodes = m.String("nodes");
    if (nodes != "merged" && nodes != "separate") {
        r.Fail(m.Given("nodes"), "scene_meshes[].nodes must be merged (the file is one instance) or separate (one instance per node of the file's root)");
    }
    s.separate_nodes = nodes == "separate";
    return s;
}

}  // namespace

std::vector<SceneMeshSpec> ReadSceneMeshes(const SpecReader& r, const YAML::Node& list) {
    if (!list.IsSequence()) r.Fail(list, "scene_meshes must be a list of meshes, each starting with '- '");
    std::vector<SceneMeshSpec> meshes;
    for (const auto& node : list) meshes.push_back(ReadSceneMesh(r, node));
    return meshes;
}

}  // namespace berrysynth::scene
