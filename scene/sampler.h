// Domain randomisation lives here and only here: spec + frame index -> frame description.
#pragma once

#include "scene/asset_library.h"
#include "scene/frame.h"
#include "scene/spec/scene_spec.h"

namespace berrysynth::scene {

// Draws everything from FrameSeed(spec.seed, frame_index), so the result depends on nothing else.
FrameDescription SampleFrame(const SceneSpec& spec, const AssetLibrary& assets, int64_t frame_index);

}  // namespace berrysynth::scene
