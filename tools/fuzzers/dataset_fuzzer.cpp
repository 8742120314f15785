// libFuzzer target: the dataset reader (exporters/coco_json.h) on arbitrary text, as
// annotations.json and as a per-frame record. Bad input must end in berrysynth::Error; what the
// reader accepts, the writer must write back into text that reads the same.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "exporters/coco_json.h"
#include "scene/error.h"

namespace {

// Parses `text`, writes it back, and requires the written text to read back into itself. An
// Error from the second read escapes on purpose: the writer wrote what the reader refuses.
template <typename Read, typename Write>
void RoundTrip(const std::string& text, Read read, Write write) {
    std::string written;
    try {
        written = write(read(text, "fuzz.json"));
    } catch (const berrysynth::Error&) {
        return;
    }
    if (write(read(written, "rewritten.json")) != written) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace berrysynth::exporters;
    const std::string text(reinterpret_cast<const char*>(data), size);
    RoundTrip(text, DatasetFromJson, DatasetToJson);
    RoundTrip(text, FrameRecordFromJson, FrameRecordToJson);
    return 0;
}
