// The readers of a spec's sections, one file each, and of the overrides that a sweep puts into a
// spec: private to the loader (spec_loader.cpp). A section's node undefined (left out of the
// spec) reads as an empty map, every key at its default.
#pragma once

#include <vector>

#include "scene/spec/spec_reader.h"

namespace berrysynth::scene {

// camera_section.cpp
CameraSpec ReadCamera(const SpecReader& r, const YAML::Node& node);
// background_section.cpp
BackgroundSpec ReadBackground(const SpecReader& r, const YAML::Node& node);
// lighting_section.cpp
AmbientSpec ReadAmbient(const SpecReader& r, const YAML::Node& node);
std::vector<LightSpec> ReadLights(const SpecReader& r, const YAML::Node& list);
// environment_section.cpp: ambient.environment, given in `ambient`
EnvironmentSpec ReadEnvironment(const SpecReader& r, const SpecMap& ambient);
// sensor_section.cpp
SensorSpec ReadSensor(const SpecReader& r, const YAML::Node& node);
OutputSpec ReadOutput(const SpecReader& r, const YAML::Node& node);
RenderQuality ReadRender(const SpecReader& r, const YAML::Node& node);
// fruit_section.cpp and foliage_section.cpp
std::vector<FruitSpec> ReadFruit(const SpecReader& r, const YAML::Node& list);
std::vector<FoliageSpec> ReadFoliage(const SpecReader& r, const YAML::Node& list);

// scene_meshes_section.cpp, with the readers of the mesh files that are not fruit
std::vector<SceneMeshSpec> ReadSceneMeshes(const SpecReader& r, const YAML::Node& list);
// A map's `mesh`, `scale` and `up_axis` (foliage[], scene_meshes[]).
SceneMeshFile ReadMeshFile(const SpecReader& r, const SpecMap& m);
// The file `as_written` (relative to the spec's folder), which must exist; else fails at
// `named_at`, its message starting with `line` (a library line's place, or "").
std::filesystem::path ExistingFile(const SpecReader& r, const YAML::Node& named_at, const std::string& as_written,
                                   const std::string& what, const std::string& line = "");

// spec_override.cpp: puts one override into this file's tree.
void ApplyOverride(SpecReader& r, const YAML::Node& root, const SpecOverride& o);

}  // namespace berrysynth::scene
