// The BOP toolkit's layout of a dataset (DATASET.md "BOP export", docs/bop.md), written next to
// the COCO files during `render --format coco,bop`:
//
// OUT/bop/camera.json, models/obj_NNNNNN.ply + models_info.json,
//         train_pbr/SSSSSS/{scene_camera,scene_gt,scene_gt_info,scene_gt_coco}.json,
//         train_pbr/SSSSSS/{rgb,depth}/IIIIII.png (hard links to the COCO files),
//         train_pbr/SSSSSS/{mask,mask_visib}/IIIIII_GGGGGG.png
//
// Like the COCO files, the per-scene JSON files and models/ are joined in Finish() from
// per-frame records under OUT/.berrysynth/bop/, which a frame writes before its COCO journal
// record, so a killed run resumes to the same bytes as an uninterrupted one.
#pragma once

#include <cstdint>
#include <filesystem>
#include <mutex>
#include <set>
#include <string>

#include "exporters/dataset.h"
#include "renderer/rendered_frame.h"
#include "scene/frame.h"

namespace berrysynth::exporters {

// BlenderProc's chunk size: scene folders hold 1000 frames each.
inline constexpr int64_t kBopFramesPerScene = 1000;

struct BopImageId {
    int64_t scene_id = 0;  // train_pbr/<scene_id>
    int64_t im_id = 0;     // key in the scene's JSON files, stem of its image files
    bool operator==(const BopImageId&) const = default;
};
BopImageId BopImageOf(int64_t frame_index);
// "bop/train_pbr/000001", relative to the dataset folder.
std::filesystem::path BopSceneDir(int64_t scene_id);

// BOP's cam_K is a pinhole matrix: a distorted camera cannot be exported. Throws Error (bad
// input) naming the camera.
void CheckBopCamera(const scene::CameraIntrinsics& camera);

class BopWriter {
public:
    // Creates the folders; on `resume`, removes half-written files of an interrupted run.
    BopWriter(std::filesystem::path dataset_dir, bool resume);

    // Writes one frame's BOP images and record. `record` is its COCO record, whose images are
    // already on disk (rgb and depth are linked to them); `depth_units` is the written depth.
    // Thread-safe for distinct frames.
    void WriteFrame(const scene::FrameDescription& frame, const renderer::RenderedFrame& rendered,
                    const FrameRecord& record, const cv::Mat& depth_units);
    // Joins the records of frames [first_frame, first_frame + frame_count) into the JSON files
    // and models/. Object ids follow the order in which assets first appear.
    void Finish(int64_t first_frame, int64_t frame_count);

private:
    // Stages the asset's PLY and info once per dataset; returns its key (a file stem).
    std::string StageModel(const scene::Asset& asset);

    std::filesystem::path dir_;  // the dataset folder
    std::set<std::string> staged_;
    std::mutex mutex_;
};

}  // namespace berrysynth::exporters
