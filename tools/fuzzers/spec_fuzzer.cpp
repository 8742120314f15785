// libFuzzer target: the scene spec parser on arbitrary text. Bad input must end in
// berrysynth::Error; any other exception, a crash, a leak or undefined behaviour is a finding.
// Run from the repository root (tools/fuzz does): the name places the text in scenes/, so that
// the seeds' includes and mesh paths resolve and the fuzzer gets past them.
#include <cstddef>
#include <cstdint>
#include <string>

#include "scene/spec/scene_spec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        berrysynth::scene::ParseSceneSpec(std::string(reinterpret_cast<const char*>(data), size),
                                          "scenes/fuzz.yaml");
    } catch (const berrysynth::Error&) {
    }
    return 0;
}
