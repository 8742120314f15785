// Writes a dataset folder frame by frame, each frame committed atomically, so that a killed
// run loses at most the frames in flight and `--resume` continues it (DATASET.md "Layout").
//
// OUT/.berrysynth/run.json        what this run renders (spec hash, frame count, date)
// OUT/.berrysynth/frames/N.json   one finished frame's record: written last, after its images
#pragma once

#include <filesystem>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "exporters/dataset.h"
#include "renderer/rendered_frame.h"
#include "scene/frame.h"

namespace berrysynth::exporters {

enum class OutputMode {
    kNew,     // the folder must be absent or empty
    kResume,  // continue the run journalled in the folder (same spec, same frames)
    kForce,   // delete berrysynth's own files in the folder first, keep anything else
};

struct RunManifest {
    std::string spec_sha256;
    uint64_t seed = 0;
    int64_t first_frame = 0;
    int64_t frame_count = 0;
    std::string date_created;
    bool bop = false;  // also write the BOP export (bop_writer.h)
    bool wagner = false;  // also write the paper's format (wagner_json.h)
};

class BopWriter;

class DatasetWriter {
public:
    // Checks and prepares `dir` for `mode`; throws Error (bad input) when the folder holds
    // files it may not touch, or (I/O) when it cannot be created.
    DatasetWriter(std::filesystem::path dir, OutputMode mode, const RunManifest& manifest,
                  const std::string& resolved_spec_yaml, std::string image_format, int jpeg_quality);
    ~DatasetWriter();

    // Frames already committed by an earlier, interrupted run.
    bool HasFrame(int64_t frame_index) const;
    // Encodes and writes one frame; returns the time spent annotating, encoding and writing.
    // Thread-safe for distinct frames.
    renderer::StageTimes WriteFrame(const scene::FrameDescription& frame, const renderer::RenderedFrame& rendered);
    // Joins the committed frames into annotations.json. Every frame of the run must be there.
    void Finish();

    const RunManifest& manifest() const { return manifest_; }

private:
    std::filesystem::path dir_;
    RunManifest manifest_;
    std::string image_format_;
    int jpeg_quality_;
    std::set<int64_t> done_;
    mutable std::mutex mutex_;
    std::unique_ptr<BopWriter> bop_;  // null unless manifest.bop
};

// Reading the journal, one way for --resume, for Finish and for the reader of a stopped run
// (coco_json.h ReadDataset), so that all three see the same frames.
//
// ".berrysynth/frames/000042.json": a frame's record, relative to the dataset folder.
std::string FrameRecordName(int64_t frame_index);
// OUT/.berrysynth/run.json; throws Error (bad input) naming the file when it cannot be read.
RunManifest ReadRunManifest(const std::filesystem::path& dir);
// The frames with a record, in frame order. A frame in flight (images written, no record) is
// not among them; a record is written after its images, so every frame listed is whole.
std::vector<int64_t> CommittedFrames(const std::filesystem::path& dir);
// The records of `frames` joined into the dataset that annotations.json holds.
Dataset JoinFrames(const std::filesystem::path& dir, const RunManifest& manifest,
                   const std::vector<int64_t>& frames);

// Writes `bytes` to `path` through a temporary file and a rename; throws Error (I/O) naming
// the path and the system's reason (for example "No space left on device").
void WriteFileAtomically(const std::filesystem::path& path, const std::string& bytes);
std::string ReadFile(const std::filesystem::path& path);
std::string Sha256Hex(const std::string& bytes);

}  // namespace berrysynth::exporters
