// libFuzzer harness for the run-directory reader (read_run_index, read_run_matrix,
// read_run_neighbors, parse_csv):
// any bytes give a consistent RunIndex or an InputError, nothing else.
// Build and run: see fuzz/README.md.
//
// The input is up to three parts separated by NUL bytes: run.json, frames.csv and the bytes of
// every matrix file run.json names (the last part may hold NULs itself; a --neighbors run's row
// list gets these bytes, and its distance list the same with the header's '<i4' read as '<f4',
// where int32 -1 is a float NaN, so valid lists can pass). frames.csv is parsed in
// memory by parse_csv first; then both files are written into one temporary directory per
// process and read back through read_run_index, as eval, transitions and path read them.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <unistd.h>

#include "seqsim/core/error.hpp"
#include "seqsim/io/csv_table.hpp"
#include "seqsim/io/run_directory.hpp"

namespace {

namespace fs = std::filesystem;

/// The per-process directory the parts are written into, removed at exit. A plain array, not a
/// std::string: a static string would be destroyed before the exit handler that reads it.
char directory_name[4096] = "";

const char* run_directory() {
  if (directory_name[0] == '\0') {
    const std::string pattern = (fs::temp_directory_path() / "seqsim-fuzz-run-XXXXXX").string();
    if (pattern.size() >= sizeof directory_name) std::abort();
    pattern.copy(directory_name, pattern.size());
    if (::mkdtemp(directory_name) == nullptr) std::abort();
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(directory_name, ec);
    });
  }
  return directory_name;
}

bool write_file(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return static_cast<bool>(out);
}

/// The next NUL-terminated part of \p rest (all of it when there is no NUL), removed from it.
std::string_view next_part(std::string_view& rest) {
  const std::size_t end = rest.find('\0');
  const std::string_view part = rest.substr(0, end);
  rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);
  return part;
}

void check_index(const seqsim::RunIndex& run) {
  // What the reader returns must be usable as is: every matrix row names one ok frame.
  for (std::size_t row = 0; row < run.rows(); ++row) {
    if (run.row_frames[row] >= run.frames.size()) __builtin_trap();
    const seqsim::RunFrame& frame = run.frame_of_row(row);
    if (frame.matrix_row != static_cast<long>(row) || frame.status != seqsim::FrameStatus::Ok) __builtin_trap();
  }
  for (const seqsim::RunFrame& frame : run.frames)
    if (frame.path.empty() || run.frame_path(frame).empty()) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  const std::string_view json = next_part(rest);
  const std::string_view csv = next_part(rest);
  const std::string_view matrix = rest;
  try {
    const seqsim::CsvTable table = seqsim::parse_csv(csv, "fuzz.csv");
    for (const seqsim::CsvRecord& record : table.records)
      if (record.fields.size() != table.header.size()) __builtin_trap();
  } catch (const seqsim::InputError&) {
  }

  const fs::path directory(run_directory());
  if (!write_file(directory / "run.json", json) || !write_file(directory / "frames.csv", csv)) std::abort();
  try {
    const seqsim::RunIndex run = seqsim::read_run_index(directory.string());
    check_index(run);
    for (std::size_t d = 0; d < run.descriptors.size() && d < 4; ++d) {
      // A name with a folder in it (or too long for one) is left missing: read_run_matrix must
      // refuse it cleanly.
      const std::string& name = run.descriptors[d].matrix;
      const bool plain = name.find('/') == std::string::npos && name != "." && name != "run.json" &&
                         name != "frames.csv" && write_file(directory / name, matrix);
      try {
        const seqsim::MatrixXfRowMajor m = seqsim::read_run_matrix(run, d);
        if (m.rows() != static_cast<Eigen::Index>(run.rows()) || m.cols() != m.rows()) __builtin_trap();
      } catch (const seqsim::InputError&) {
      }
      if (plain) fs::remove(directory / name);
      const std::string& rows_name = run.descriptors[d].neighbors;
      const std::string& distances_name = run.descriptors[d].neighbor_distances;
      const auto placeable = [](const std::string& file) {
        return !file.empty() && file.find('/') == std::string::npos && file != "." && file != "run.json" &&
               file != "frames.csv";
      };
      if (!placeable(rows_name) || !placeable(distances_name)) continue;
      std::string as_float(matrix);
      if (const auto at = as_float.find("'<i4'"); at != std::string::npos) as_float.replace(at, 5, "'<f4'");
      write_file(directory / rows_name, matrix);
      write_file(directory / distances_name, as_float);
      try {
        const seqsim::RunNeighbors lists = seqsim::read_run_neighbors(run, d);
        const auto n = static_cast<Eigen::Index>(run.rows());
        if (lists.rows.rows() != n || lists.distances.rows() != n || lists.distances.cols() != lists.rows.cols())
          __builtin_trap();
        for (Eigen::Index i = 0; i < n; ++i)
          for (Eigen::Index c = 0; c < lists.rows.cols(); ++c) {
            const int j = lists.rows(i, c);
            if (j < -1 || j >= n || j == i || (j == -1) != std::isnan(lists.distances(i, c))) __builtin_trap();
          }
      } catch (const seqsim::InputError&) {
      }
      fs::remove(directory / rows_name);
      fs::remove(directory / distances_name);
    }
  } catch (const seqsim::InputError&) {
  }
  return 0;
}
