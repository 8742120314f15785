#include "tools/pipeline/merge.h"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>

#include "exporters/coco_json.h"
#include "exporters/dataset_writer.h"
#include "exporters/wagner_json.h"
#include "scene/error.h"

namespace berrysynth::pipeline {
namespace fs = std::filesystem;

void MergeDatasets(const std::vector<fs::path>& shards, const fs::path& out) {
    if (shards.empty()) ThrowBadInput("merge needs at least one dataset");
    std::error_code ec;
    if (fs::exists(out, ec) && !fs::is_empty(out, ec)) ThrowBadInput(out.string() + ": the output folder already holds files; choose an empty one");
    exporters::Dataset merged;
    std::map<int64_t, fs::path> owner;  // frame index -> shard
    bool wagner = false;                // the shards have wagner/dataset.json
    for (const fs::path& shard : shards) {
        if (!fs::is_regular_file(shard / "annotations.json")) {
            ThrowBadInput(shard.string() + ": no annotations.json: the shard is unfinished; complete it with render --resume first");
        }
        if (fs::exists(shard / "bop")) {
            ThrowBadInput(shard.string() + ": has a BOP export, which merge does not join (its object ids and scene folders span the whole run); render the run in one folder with --format coco,bop, or merge shards rendered with --format coco");
        }
        // The paper's format is a view of annotations.json: merged, it is written again.
        const bool shard_wagner = fs::is_regular_file(shard / "wagner" / "dataset.json");
        if (&shard == &shards.front()) {
            wagner = shard_wagner;
        } else if (shard_wagner != wagner) {
            ThrowBadInput(shard.string() + ": " + (shard_wagner ? "has" : "has no") + " wagner/dataset.json, unlike " +
                          shards.front().string() + "; merge shards rendered with the same --format");
        }
        exporters::Dataset d = exporters::ReadDataset(shard);
        if (&shard == &shards.front()) {
            merged.info = d.info;
        } else if (d.info.scene_spec_sha256 != merged.info.scene_spec_sha256 || d.info.seed != merged.info.seed) {
            ThrowBadInput(shard.string() + ": was rendered from a different spec or seed than " + shards.front().string() +
                          " (scene_spec_sha256 or seed differ); merge only shards of one run");
        }
        for (exporters::FrameRecord& f : d.frames) {
            const auto [it, fresh] = owner.emplace(f.image.frame_index, shard);
            if (!fresh) {
                ThrowBadInput(shard.string() + ": frame " + std::to_string(f.image.frame_index) + " is also in " + it->second.string() + "; shards must not overlap");
            }
            merged.frames.push_back(std::move(f));
        }
    }
    std::sort(merged.frames.begin(), merged.frames.end(),
              [](const exporters::FrameRecord& a, const exporters::FrameRecord& b) { return a.image.frame_index < b.image.frame_index; });
    for (const char* sub : {"rgb", "depth", "instances"}) {
        fs::create_directories(out / sub, ec);
        if (ec) ThrowIo("cannot create " + (out / sub).string() + ": " + ec.message());
    }
    for (const exporters::FrameRecord& f : merged.frames) {
        const fs::path& from = owner[f.image.frame_index];
        for (const std::string& name : {f.image.file_name, f.image.depth_file_name, f.image.instances_file_name}) {
            fs::copy_file(from / name, out / name, fs::copy_options::overwrite_existing, ec);
            if (ec) ThrowIo("cannot copy " + (from / name).string() + " to " + out.string() + ": " + ec.message());
        }
        // The optional IR pair (output.ir_images), under the frame's stem.
        const std::string ir_name = fs::path(f.image.file_name).stem().string() + ".png";
        for (const char* sub : {"ir_left", "ir_right"}) {
            if (!fs::is_regular_file(from / sub / ir_name)) continue;
            fs::create_directories(out / sub, ec);
            fs::copy_file(from / sub / ir_name, out / sub / ir_name, fs::copy_options::overwrite_existing, ec);
            if (ec) ThrowIo("cannot copy " + (from / sub / ir_name).string() + " to " + out.string() + ": " + ec.message());
        }
    }
    exporters::WriteFileAtomically(out / "scene.yaml", exporters::ReadFile(shards.front() / "scene.yaml"));
    if (wagner) exporters::WriteWagnerDataset(out, merged);
    exporters::WriteFileAtomically(out / "annotations.json", exporters::DatasetToJson(merged));
}

}  // namespace berrysynth::pipeline
