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

// Reads OUT/annotations.json; throws Error with the path on failure. Where a run stopped before
// writing it (a kill, a full disk), reads the frames it finished from its journal
// (dataset_writer.h) instead, as annotations.json will hold them, and sets `unfinished`.
Dataset ReadDataset(const std::filesystem::path& dataset_dir);
// "OUT: unfinished run: K of N frames finished (annotations.json is written when `render
// --resume` completes it)", for the commands to print on stderr.
std::string UnfinishedRunNote(const std::filesystem::path& dataset_dir, const RunProgress& progress);

}  // namespace berrysynth::exporters
