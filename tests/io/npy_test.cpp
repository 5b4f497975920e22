#include <catch2/catch.hpp>

#include <filesystem>
#include <stdexcept>

#include "seqsim/io/atomic_file.hpp"
#include "seqsim/io/npy.hpp"
#include "test_support.hpp"

using namespace seqsim;

TEST_CASE("NPY files round-trip and carry a v1 header padded to 64 bytes") {
  const std::string dir = test::fresh_directory("npy");
  MatrixXfRowMajor m(3, 5);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 5; ++j) m(i, j) = static_cast<float>(i * 10 + j) + 0.25f;
  write_npy(dir + "/m.npy", m);
  const std::string bytes = test::read_text(dir + "/m.npy");
  REQUIRE(bytes.size() > 10);
  CHECK(bytes.substr(0, 8) == std::string("\x93NUMPY\x01\x00", 8));
  const std::size_t header = static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
  CHECK((10 + header) % 64 == 0);
  CHECK(bytes.find("'shape': (3, 5)") != std::string::npos);
  CHECK(bytes.size() == 10 + header + 15 * 4);
  CHECK(read_npy(dir + "/m.npy") == m);
}

TEST_CASE("an atomic file that is not committed leaves nothing behind") {
  const std::string dir = test::fresh_directory("atomic");
  {
    AtomicFile file(dir + "/out.csv");
    file.stream() << "partial";
  }
  CHECK(std::filesystem::is_empty(dir));
  write_file_atomically(dir + "/out.csv", "complete\n");
  CHECK(test::read_text(dir + "/out.csv") == "complete\n");
  CHECK(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()) == 1);
}

TEST_CASE("an NPY row writer completes the shape at commit and shows nothing before") {
  const std::string dir = test::fresh_directory("npy_rows");
  MatrixXfRowMajor m(4, 3);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = static_cast<float>(i) - 0.5f * static_cast<float>(j);
  {
    NpyRowWriter writer(dir + "/rows.npy", 3);
    for (int i = 0; i < 4; ++i) writer.append(m.row(i).data());
    CHECK(writer.rows() == 4);
    CHECK_FALSE(std::filesystem::exists(dir + "/rows.npy"));  // only the temporary so far
    // Each row is read back as written, before the shape is complete and after the rename.
    Eigen::RowVector3f back;
    for (int i : {2, 0, 3}) {
      writer.read_row(i, back.data());
      CHECK(back == m.row(i));
    }
    CHECK_THROWS_AS(writer.read_row(4, back.data()), std::logic_error);
    writer.commit();
    writer.read_row(1, back.data());
    CHECK(back == m.row(1));
  }
  CHECK(read_npy(dir + "/rows.npy") == m);
  NpyRowReader reader(dir + "/rows.npy");
  CHECK(reader.rows() == 4);
  CHECK(reader.cols() == 3);
  MatrixXfRowMajor block(2, 3);
  reader.read_rows(1, 2, block.data());
  CHECK(block == m.middleRows(1, 2));
  CHECK_THROWS_AS(reader.read_rows(3, 2, block.data()), std::logic_error);
  const std::string bytes = test::read_text(dir + "/rows.npy");
  const std::size_t header = static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
  CHECK((10 + header) % 64 == 0);
  CHECK(bytes.find("'shape': (4, 3)") != std::string::npos);
  CHECK(bytes.size() == 10 + header + 12 * 4);
  CHECK(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()) == 1);

  // No row: a 0 x D array; a writer never committed (a failed run) leaves nothing behind.
  {
    NpyRowWriter writer(dir + "/empty.npy", 7);
    writer.commit();
  }
  CHECK(read_npy(dir + "/empty.npy").rows() == 0);
  CHECK(read_npy(dir + "/empty.npy").cols() == 7);
  {
    NpyRowWriter writer(dir + "/lost.npy", 3);
    writer.append(m.row(0).data());
  }
  CHECK_FALSE(std::filesystem::exists(dir + "/lost.npy"));
  CHECK(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()) == 2);
}
