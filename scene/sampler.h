// Domain randomisation lives here and only here: spec + frame index -> frame description.
#pragma once

#include "scene/asset_library.h"
#include "scene/frame.h"
#include "scene/spec/scene_spec.h"

namespace berrysynth::scene {

// Draws everything from FrameSeed(spec.seed, frame_index), so the result depends on nothing else.
FrameDescription SampleFrame(const SceneSpec& spec, const AssetLibrary& assets, int64_t frame_index);

// Generates every variant of the spec's procedural groups (`variants: N`) into the library's
// cache on `threads` threads, so that frames find them ready. Frames are the same without it.
void GenerateVariants(const SceneSpec& spec, const AssetLibrary& assets, int threads);

}  // namespace berrysynth::scene
