// The paper's evaluation figures, drawn with OpenCV (no plotting library in Debian's C++ world
// that the project would want to depend on):
//   Fig. 6  ErrorHistogram      distribution of angular errors
//   Fig. 7  ErrorMap            test errors over azimuth x elevation on the training coverage
//   Fig. 8  BestWorstSheet      the best and worst crops with true and predicted arrows
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "estimator/orientation_model.h"
#include "estimator/sample_set.h"

namespace berrysynth::estimator {

cv::Mat ErrorHistogram(const std::vector<double>& errors_deg, const std::string& title);

// Background: training samples per 10-degree cell (white none, darker more); dots: test fruit at
// their true azimuth/elevation coloured by error (0 to 60+ degrees).
cv::Mat ErrorMap(const std::vector<Sample>& samples, const std::vector<double>& errors_deg,
                 const Coverage& coverage, const std::string& title);

// `count` lowest-error crops in the first row(s), `count` highest-error ones below. Arrows are
// the image-plane projection of the unit vector from the crop centre (green true, red
// predicted); a filled dot at the arrow's head means the tip points towards the camera.
cv::Mat BestWorstSheet(const SampleSet& set, const std::vector<Eigen::Vector3d>& predicted,
                       const std::vector<double>& errors_deg, int count);

// Throws Error (I/O) when cv::imwrite fails.
void WritePng(const std::string& path, const cv::Mat& image);

}  // namespace berrysynth::estimator
