#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "scene/error.h"
#include "scene/mesh_inspect.h"
#include "scene/mesh_loader.h"
#include "tools/commands.h"

namespace berrysynth::tools {

Command AddInspectCommand(CLI::App& app) {
    struct Args {
        std::filesystem::path mesh;
        bool json = false;
        double scale = 1;
    };
    auto args = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand("inspect", "Triangle count, bounding box, units guess, principal axes and a suggested stem and tip of a mesh file");
    sub->add_option("mesh", args->mesh, "Any mesh file a spec's fruit[].mesh accepts")->required();
    sub->add_flag("--json", args->json, "One JSON object instead of text");
    sub->add_option("--scale", args->scale, "The spec's fruit[].scale (mesh units to metres) for the units guess and lengths")->check(CLI::Range(1e-6, 1e6));
    return {sub, [args] {
                const FileLoc at{"berrysynth inspect"};
                if (!std::filesystem::is_regular_file(args->mesh)) ThrowAt(at, "mesh '" + args->mesh.string() + "' not found");
                const scene::MeshFile file = scene::LoadMesh(args->mesh, at);
                const scene::MeshInspection r = scene::InspectMesh(file.mesh, args->scale);
                const auto vec = [](const auto& v) { return std::vector<double>{v.x(), v.y(), v.z()}; };
                nlohmann::ordered_json j{{"mesh", args->mesh.string()},
                                         {"triangles", file.mesh.TriangleCount()},
                                         {"vertices", file.mesh.positions.size()},
                                         {"bbox", {{"min", vec(r.bounds.min)}, {"max", vec(r.bounds.max)}, {"size", vec(r.bounds.Size())}}},
                                         {"scale", args->scale},
                                         {"size_m", vec(r.bounds.Size().cast<double>() * args->scale)},
                                         {"units_guess", r.units_guess},
                                         {"suggested_scale", r.suggested_scale},
                                         {"centroid", vec(r.centroid)}};
                for (int k = 0; k < 3; ++k) j["principal_axes"].push_back({{"axis", vec(r.principal_axes[k])}, {"sd", r.principal_sd[k]}});
                j["suggested"] = {{"stem", vec(r.stem)}, {"tip", vec(r.tip)}, {"length_m", (r.tip - r.stem).norm() * args->scale}};
                j["file_nodes"] = file.stem ? nlohmann::ordered_json{{"stem", vec(*file.stem)}, {"tip", vec(*file.tip)}} : nullptr;
                if (args->json) {
                    std::cout << j.dump() << "\n";
                    return 0;
                }
                const auto text = [](const std::vector<double>& v) {
                    char s[96];
                    std::snprintf(s, sizeof s, "[%.6g, %.6g, %.6g]", v[0], v[1], v[2]);
                    return std::string(s);
                };
                std::cout << "mesh: " << args->mesh.string() << "\ntriangles: " << j["triangles"] << ", vertices: " << j["vertices"]
                          << "\nbounding box (mesh units): min " << text(j["bbox"]["min"]) << " max " << text(j["bbox"]["max"]) << " size "
                          << text(j["bbox"]["size"]) << "\nunits guess: " << r.units_guess << " (spec scale " << r.suggested_scale << ")\n";
                for (int k = 0; k < 3; ++k) std::cout << "principal axis " << k + 1 << ": " << text(vec(r.principal_axes[k])) << " sd " << r.principal_sd[k] << "\n";
                std::cout << "suggested fruit axis: stem: " << text(vec(r.stem)) << ", tip: " << text(vec(r.tip)) << " (length "
                          << j["suggested"]["length_m"].get<double>() * 1000 << " mm)\n";
                if (file.stem) {
                    std::cout << "file nodes: stem: " << text(vec(*file.stem)) << ", tip: " << text(vec(*file.tip)) << "\n";
                } else {
                    std::cout << "file nodes: none (give stem and tip in the spec)\n";
                }
                return 0;
            }};
}

}  // namespace berrysynth::tools
