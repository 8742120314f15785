// `berrysynth validate`: proves that every label of a dataset agrees with its files.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace berrysynth::exporters {

struct Problem {
    std::string file;  // the file the problem is in, relative to the dataset folder
    long long id = 0;  // the annotation (or image) id, 0 when the problem is file-wide
    std::string what;  // what is wrong: "bbox: expected [1, 2, 3, 4], found [1, 2, 3, 5]"
    std::string ToString() const;
};

struct ValidationReport {
    std::vector<Problem> problems;
    long long images = 0;
    long long annotations = 0;
};

ValidationReport ValidateDataset(const std::filesystem::path& dir, int threads);

}  // namespace berrysynth::exporters
