#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "scene/error.h"
#include "scene/mesh_writer.h"
#include "scene/procedural/strawberry.h"
#include "tools/commands.h"

namespace berrysynth::tools {

Command AddMakeBerryCommand(CLI::App& app) {
    struct Args {
        std::string shape = "conical";
        std::filesystem::path out;
        scene::StrawberryParams p;
        double width_mm = 0;
        bool with_peduncle = false;
    };
    auto args = std::make_shared<Args>();
    CLI::App* sub = app.add_subcommand("make-berry", "Write a procedural strawberry mesh (PLY, OBJ or GLB with stem and tip nodes) and print its stem and tip");
    sub->add_option("-o,--out", args->out, "Output mesh: .ply, .obj or .glb")->required();
    sub->add_option("--shape", args->shape, "conical, long_conical, globose, cordate, biconical, wedged, ovoid, oblate");
    sub->add_option("--seed", args->p.seed, "Seed of the random details");
    sub->add_option("--width-mm", args->width_mm, "Largest diameter (default: the shape's typical value)");
    sub->add_option("--ripeness", args->p.ripeness, "0 green, 0.35 white, 0.6 turning, 0.85 red, 1 dark red");
    sub->add_option("--lod", args->p.lod, "Level of detail in [0, 1]");
    sub->add_flag("--peduncle", args->with_peduncle, "Include the fruit stalk in the mesh");
    return {sub, [args] {
                const auto shape = scene::ParseShape(args->shape);
                if (!shape) ThrowBadInput("--shape: unknown shape '" + args->shape + "' (valid: conical, long_conical, globose, cordate, biconical, wedged, ovoid, oblate)");
                scene::StrawberryParams p = scene::DefaultStrawberry(*shape);
                p.seed = args->p.seed;
                p.ripeness = args->p.ripeness;
                p.lod = args->p.lod;
                if (args->width_mm > 0) p.width_m = args->width_mm / 1000;
                scene::Strawberry berry = scene::GenerateStrawberry(p);
                if (args->with_peduncle) berry.fruit.Append(berry.peduncle);
                // A GLB also holds the axis, as the empty nodes "stem" and "tip" a spec reads.
                scene::WriteMeshFile(berry.fruit, args->out, {{"stem", berry.stem}, {"tip", berry.tip}});
                const auto vec = [](const Eigen::Vector3f& v) { return std::vector<double>{v.x(), v.y(), v.z()}; };
                std::cout << nlohmann::ordered_json{{"mesh", args->out.string()}, {"shape", scene::ShapeName(*shape)},
                                                    {"seed", p.seed}, {"stem", vec(berry.stem)}, {"tip", vec(berry.tip)},
                                                    {"length_m", (berry.tip - berry.stem).norm()}, {"width_m", p.width_m},
                                                    {"ripeness", scene::RipenessName(p.ripeness)},
                                                    {"triangles", berry.fruit.TriangleCount()}}.dump()
                          << "\n";
                return 0;
            }};
}

}  // namespace berrysynth::tools
