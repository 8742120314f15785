// `berrysynth validate`: proves that every label of a dataset agrees with its files.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "exporters/dataset.h"

namespace berrysynth::analysis {

struct Problem {
    std::string file;  // the file the problem is in, relative to the dataset folder
    long long id = 0;  // the annotation (or image) id, 0 when the problem is file-wide
    std::string what;      // what is wrong: "bbox", or a sentence when nothing is compared
    std::string expected;  // "[1, 2, 3, 4]"; empty when `what` says it all
    std::string found;     // "[1, 2, 3, 5]"
    // "annotations.json: id 3: bbox: expected [1, 2, 3, 4], found [1, 2, 3, 5]"
    std::string ToString() const;
};

struct ValidationReport {
    std::vector<Problem> problems;
    long long images = 0;
    long long annotations = 0;
    // A stopped run (no annotations.json): its finished frames are checked, each against its
    // journal record; the frames not yet rendered are no problem, but the dataset is not ok.
    std::optional<exporters::RunProgress> unfinished;
    bool ok() const { return problems.empty() && !unfinished; }
};

ValidationReport ValidateDataset(const std::filesystem::path& dir, int threads);
// {"images", "annotations", "problems": [{"file", "id", "what", "expected", "found"}],
// "unfinished", "ok"}; id, expected and found are null where ToString() leaves them out;
// unfinished is {"finished", "frame_count"} for a stopped run, else null.
std::string ValidationReportToJson(const ValidationReport& report);

}  // namespace berrysynth::analysis
