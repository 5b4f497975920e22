#include "test_support.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "seqsim/geometry/primitives.hpp"
#include "seqsim/io/csv_table.hpp"

namespace seqsim::test {

std::vector<NamedShape> test_shapes() {
  return {{"sphere", icosphere(4, 1.0)},
          {"cube", box(Eigen::Vector3d(1.0, 1.0, 1.0), 10)},
          {"cylinder", cylinder(0.5, 2.0, 64, 16)},
          {"torus", torus(1.0, 0.3, 96, 48)},
          {"slab", box(Eigen::Vector3d(2.0, 0.6, 0.3), 10)}};
}

Eigen::Matrix3d some_rotation(double angle_radians) {
  return Eigen::AngleAxisd(angle_radians, Eigen::Vector3d(1.0, 2.0, 3.0).normalized()).toRotationMatrix();
}

std::string fresh_directory(const std::string& name) {
  static std::atomic<int> counter{0};
  const char* root = std::getenv("SEQSIM_TEST_TMP");
  const std::filesystem::path base = root ? root : "/tmp/seqsim-tests";
  const auto dir = base / (name + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

int run_cli(const std::string& arguments, std::string* output) {
  const std::string command = std::string(SEQSIM_CLI_PATH) + " " + arguments + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return -1;
  std::string captured;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) captured.append(buffer, n);
  const int status = ::pclose(pipe);
  if (output) *output = captured;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string shared_data_dir() {
  const std::filesystem::path dir = std::filesystem::path(SEQSIM_SHARED_DIR) / "data";
  return std::filesystem::exists(dir / "README.md") ? dir.string() : std::string();
}

}  // namespace seqsim::test

#include "seqsim/io/obj_writer.hpp"

namespace seqsim::test {
std::vector<std::string> write_breathing_sequence(const std::string& directory, int frames) {
  std::vector<std::string> paths;
  const TriangleSoup sphere = icosphere(3, 0.5);
  for (int k = 0; k < frames; ++k) {
    TriangleSoup frame = sphere;
    frame.V.col(0) *= 1.0 + 0.4 * std::sin(0.7 * k);
    frame.V.col(1) *= 1.0 + 0.2 * std::cos(0.3 * k);
    paths.push_back(directory + "/frame_" + std::to_string(k) + ".obj");
    write_obj(paths.back(), frame);
  }
  return paths;
}
std::vector<std::string> csv_column(const std::string& csv, const std::string& name) {
  const CsvTable table = parse_csv(csv, "frames.csv");
  const std::size_t column = table.required_column(name);
  std::vector<std::string> values;
  for (const CsvRecord& record : table.records) values.push_back(record.fields[column]);
  return values;
}

}  // namespace seqsim::test
