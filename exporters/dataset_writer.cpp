#include "exporters/dataset_writer.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "exporters/annotator.h"
#include "exporters/bop_writer.h"
#include "exporters/coco_json.h"
#include "exporters/png_encoder.h"
#include "exporters/wagner_json.h"
#include "scene/error.h"

namespace berrysynth::exporters {
namespace fs = std::filesystem;
namespace {

// Everything berrysynth writes at the top of a dataset folder; --force deletes only these.
const char* const kOwnEntries[] = {"rgb", "depth", "instances", "annotations.json", "scene.yaml",
                                   ".berrysynth", "bop", "wagner", "ir_left", "ir_right"};

std::string ManifestJson(const RunManifest& m) {
    nlohmann::ordered_json j{{"spec_sha256", m.spec_sha256}, {"seed", m.seed},
                             {"first_frame", m.first_frame}, {"frame_count", m.frame_count},
                             {"date_created", m.date_created}, {"bop", m.bop}};
    // Only when set, so that a run without it journals the bytes it always did.
    if (m.wagner) j["wagner"] = true;
    return j.dump(1);
}

std::string Encode(const cv::Mat& image, const std::string& ext, int jpeg_quality, const fs::path& path) {
    if (ext == ".png") return EncodePng(image);
    std::vector<uchar> bytes;
    if (!cv::imencode(ext, image, bytes, {cv::IMWRITE_JPEG_QUALITY, jpeg_quality})) ThrowIo("cannot encode " + path.string());
    return std::string(bytes.begin(), bytes.end());
}

}  // namespace

void WriteFileAtomically(const fs::path& path, const std::string& bytes) {
    const fs::path tmp = path.string() + ".tmp";
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) ThrowIo("cannot write " + path.string() + ": " + std::strerror(errno));
    size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0) {
            if (errno == EINTR) continue;
            const int e = errno;
            ::close(fd);
            ::unlink(tmp.c_str());
            ThrowIo("cannot write " + path.string() + ": " + std::strerror(e) +
                    (e == ENOSPC ? " (free some space, then run again with --resume)" : ""));
        }
        done += static_cast<size_t>(n);
    }
    if (::close(fd) != 0 || std::rename(tmp.c_str(), path.c_str()) != 0) {
        const int e = errno;
        ::unlink(tmp.c_str());
        ThrowIo("cannot write " + path.string() + ": " + std::strerror(e) +
                (e == ENOSPC ? " (free some space, then run again with --resume)" : ""));
    }
}

std::string ReadFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) ThrowIo("cannot read " + path.string());
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

DatasetWriter::DatasetWriter(fs::path dir, OutputMode mode, const RunManifest& manifest,
                             const std::string& resolved_spec_yaml, std::string image_format, int jpeg_quality)
    : dir_(std::move(dir)), manifest_(manifest), image_format_(std::move(image_format)), jpeg_quality_(jpeg_quality) {
    std::error_code ec;
    const fs::path journal = dir_ / ".berrysynth";
    const bool exists = fs::exists(dir_, ec);
    if (exists && !fs::is_directory(dir_)) ThrowBadInput(dir_.string() + ": exists and is not a folder");
    if (mode == OutputMode::kResume) {
        if (!fs::is_regular_file(journal / "run.json")) {
            ThrowBadInput(dir_.string() + ": nothing to resume (no .berrysynth/run.json); run without --resume");
        }
        const RunManifest old = ReadRunManifest(dir_);
        if (old.spec_sha256 != manifest_.spec_sha256 || old.seed != manifest_.seed ||
            old.first_frame != manifest_.first_frame || old.frame_count != manifest_.frame_count ||
            old.bop != manifest_.bop || old.wagner != manifest_.wagner) {
            ThrowBadInput(dir_.string() + ": was started with a different spec, seed, frame range or --format; resume with the same arguments, or use --force to start over");
        }
        manifest_.date_created = old.date_created;
        for (int64_t i : CommittedFrames(dir_)) done_.insert(i);
        for (const auto& entry : fs::directory_iterator(journal / "frames")) {
            if (entry.path().extension() == ".tmp") fs::remove(entry.path());
        }
        // A kill mid-write leaves a half-written image or index; its frame is rendered again.
        for (const char* sub : {"rgb", "depth", "instances", "ir_left", "ir_right"}) {
            for (const auto& entry : fs::directory_iterator(dir_ / sub, ec)) {
                if (entry.path().extension() == ".tmp") fs::remove(entry.path(), ec);
            }
        }
        fs::remove(dir_ / "annotations.json.tmp", ec);
    } else if (exists && !fs::is_empty(dir_)) {
        if (mode == OutputMode::kNew) {
            ThrowBadInput(dir_.string() + ": the output folder already holds files; pass --resume to continue an interrupted run, --force to replace berrysynth's files, or choose another folder");
        }
        for (const char* own : kOwnEntries) fs::remove_all(dir_ / own, ec);
        if (ec) ThrowIo("cannot clear " + dir_.string() + ": " + ec.message());
    }
    for (const char* sub : {"rgb", "depth", "instances", ".berrysynth/frames"}) {
        fs::create_directories(dir_ / sub, ec);
        if (ec) ThrowIo("cannot create " + (dir_ / sub).string() + ": " + ec.message());
    }
    if (mode != OutputMode::kResume) {
        WriteFileAtomically(dir_ / "scene.yaml", resolved_spec_yaml);
        WriteFileAtomically(journal / "run.json", ManifestJson(manifest_));
    }
    if (manifest_.bop) bop_ = std::make_unique<BopWriter>(dir_, mode == OutputMode::kResume);
}

DatasetWriter::~DatasetWriter() = default;

bool DatasetWriter::HasFrame(int64_t frame_index) const {
    std::lock_guard lock(mutex_);
    return done_.count(frame_index) > 0;
}

renderer::StageTimes DatasetWriter::WriteFrame(const scene::FrameDescription& frame, const renderer::RenderedFrame& rendered) {
    renderer::StageTimes t;
    auto clock = std::chrono::steady_clock::now();
    // Adds the milliseconds since the last lap to `ms`.
    const auto lap = [&](double& ms) {
        const auto now = std::chrono::steady_clock::now();
        ms += std::chrono::duration<double, std::milli>(now - clock).count();
        clock = now;
    };
    const cv::Mat depth_units = QuantiseDepth(rendered.depth_m, kDepthUnitM);
    FrameRecord record = Annotate(frame, rendered);
    lap(t.annotate_ms);
    const std::string ext = image_format_ == "jpg" ? ".jpg" : ".png";
    const std::string stem = FrameStem(frame.frame_index);
    record.image.file_name = "rgb/" + stem + ext;
    const std::pair<const cv::Mat*, std::string> images[] = {
        {&rendered.color_bgr, record.image.file_name},
        {&depth_units, record.image.depth_file_name},
        {&rendered.instance_ids, record.image.instances_file_name},
        {&rendered.ir_left, "ir_left/" + stem + ".png"},
        {&rendered.ir_right, "ir_right/" + stem + ".png"}};
    for (const auto& [image, name] : images) {
        if (image->empty()) continue;  // no IR pair (only active stereo has one, on request)
        const fs::path path = dir_ / name;
        if (name.starts_with("ir_")) fs::create_directories(path.parent_path());
        const std::string bytes = Encode(*image, name.ends_with(".jpg") ? ".jpg" : ".png", jpeg_quality_, path);
        lap(t.encode_ms);
        WriteFileAtomically(path, bytes);
        lap(t.write_ms);
    }
    if (bop_) bop_->WriteFrame(frame, rendered, record, depth_units);
    // The record is the commit point: a frame without one is rendered again on --resume.
    WriteFileAtomically(dir_ / FrameRecordName(frame.frame_index), FrameRecordToJson(record));
    lap(t.write_ms);
    std::lock_guard lock(mutex_);
    done_.insert(frame.frame_index);
    return t;
}

void DatasetWriter::Finish() {
    std::vector<int64_t> frames;
    for (int64_t i = manifest_.first_frame; i < manifest_.first_frame + manifest_.frame_count; ++i) frames.push_back(i);
    const Dataset d = JoinFrames(dir_, manifest_, frames);
    if (bop_) bop_->Finish(manifest_.first_frame, manifest_.frame_count);
    if (manifest_.wagner) WriteWagnerDataset(dir_, d);
    WriteFileAtomically(dir_ / "annotations.json", DatasetToJson(d));
}

std::string FrameRecordName(int64_t frame_index) { return ".berrysynth/frames/" + FrameStem(frame_index) + ".json"; }

RunManifest ReadRunManifest(const fs::path& dir) {
    const fs::path path = dir / ".berrysynth" / "run.json";
    const auto j = nlohmann::json::parse(ReadFile(path), nullptr, false);
    if (!j.is_object()) ThrowBadInput(path.string() + ": not a run manifest (JSON object); render again with --force");
    // Values no run writes where a key is missing, so that such a manifest matches no resume.
    RunManifest m;
    m.spec_sha256 = j.value("spec_sha256", "");
    m.seed = j.value("seed", uint64_t{0});
    m.first_frame = j.value("first_frame", int64_t{-1});
    m.frame_count = j.value("frame_count", int64_t{-1});
    m.date_created = j.value("date_created", "");
    m.bop = j.value("bop", false);
    m.wagner = j.value("wagner", false);
    return m;
}

std::vector<int64_t> CommittedFrames(const fs::path& dir) {
    const fs::path journal = dir / ".berrysynth" / "frames";
    std::vector<int64_t> frames;
    std::error_code ec;
    for (fs::directory_iterator it(journal, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string stem = it->path().stem().string();
        // Skips N.json.tmp, a record in flight, and whatever berrysynth did not write.
        if (it->path().extension() != ".json" || stem.empty() || stem.size() > 18 ||
            stem.find_first_not_of("0123456789") != std::string::npos) {
            continue;
        }
        frames.push_back(std::stoll(stem));
    }
    if (ec) ThrowIo("cannot read " + journal.string() + ": " + ec.message());
    std::sort(frames.begin(), frames.end());
    return frames;
}

Dataset JoinFrames(const fs::path& dir, const RunManifest& manifest, const std::vector<int64_t>& frames) {
    Dataset d;
    d.info.generator = std::string("berrysynth ") + BERRYSYNTH_VERSION;
    d.info.date_created = manifest.date_created;
    d.info.seed = manifest.seed;
    d.info.scene_spec_sha256 = manifest.spec_sha256;
    d.frames.reserve(frames.size());
    for (int64_t i : frames) {
        const fs::path record = dir / FrameRecordName(i);
        d.frames.push_back(FrameRecordFromJson(ReadFile(record), record.string()));
    }
    return d;
}

}  // namespace berrysynth::exporters
