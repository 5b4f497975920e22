#pragma once
// Helpers shared by the test executables.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "seqsim/geometry/triangle_soup.hpp"

namespace seqsim::test {

/// A named closed shape built in code, for tests that run one check over several shapes.
struct NamedShape {
  std::string name;
  TriangleSoup mesh;
};
/// Sphere, cube, cylinder, torus and an elongated box: the invariance-test set.
std::vector<NamedShape> test_shapes();

/// A rotation about a fixed, non-axis-aligned direction.
Eigen::Matrix3d some_rotation(double angle_radians = 0.7);

/// A fresh empty directory under the build tree (or /tmp), unique per call.
std::string fresh_directory(const std::string& name);

/// Writes \p text to \p path.
void write_text(const std::string& path, const std::string& text);
std::string read_text(const std::string& path);

/// Runs the seqsim executable with \p arguments (shell-quoted here), returns its exit status;
/// stdout and stderr are captured into \p output when given.
int run_cli(const std::string& arguments, std::string* output = nullptr);

/// Whether ../shared/data exists beside the checkout (real captures for optional tests).
std::string shared_data_dir();

/// The values of the column named \p name of CSV text (frames.csv), read with the project's
/// CSV reader. \throw InputError when there is no such column.
std::vector<std::string> csv_column(const std::string& csv, const std::string& name);

}  // namespace seqsim::test

namespace seqsim::test {
/// Writes \p frames small OBJ frames (ellipsoids breathing along x) into \p directory as
/// frame_<k>.obj without zero padding, so natural order differs from plain string order.
std::vector<std::string> write_breathing_sequence(const std::string& directory, int frames);
}  // namespace seqsim::test
