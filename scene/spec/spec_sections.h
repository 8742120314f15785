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

// spec_override.cpp: puts one override into this file's tree.
void ApplyOverride(SpecReader& r, const YAML::Node& root, const SpecOverride& o);

}  // namespace berrysynth::scene
