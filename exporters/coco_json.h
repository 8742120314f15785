// annotations.json <-> Dataset (DATASET.md). The only file that knows the JSON layout.
#pragma once

#include <filesystem>
#include <string>

#include "exporters/dataset.h"

namespace berrysynth::exporters {

std::string FrameRecordToJson(const FrameRecord& frame);
// Throws Error (bad input) naming `source` and the offending key on malformed JSON.
FrameRecord FrameRecordFromJson(const std::string& text, const std::string& source);

std::string DatasetToJson(const Dataset& dataset);
Dataset DatasetFromJson(const std::string& text, const std::string& source);

// Reads OUT/annotations.json; throws Error with the path on failure.
Dataset ReadDataset(const std::filesystem::path& dataset_dir);

}  // namespace berrysynth::exporters
