#include "seqsim/output/view_page.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unordered_map>

#include "seqsim/core/axis.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/geometry/decimation.hpp"
#include "seqsim/io/atomic_file.hpp"
#include "seqsim/io/csv_table.hpp"
#include "seqsim/io/mesh_reader.hpp"
#include "seqsim/io/npy.hpp"
#include "seqsim/io/run_directory.hpp"
#include "seqsim/pipeline/progress.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace seqsim {
namespace {

std::string base64(const std::string& bytes) {
  static const char table[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  const auto byte = [&](std::size_t k) { return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[k])); };
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = byte(i) << 16 | byte(i + 1) << 8 | byte(i + 2);
    out += table[v >> 18 & 63];
    out += table[v >> 12 & 63];
    out += table[v >> 6 & 63];
    out += table[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const std::uint32_t v = byte(i) << 16;
    out += table[v >> 18 & 63];
    out += table[v >> 12 & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const std::uint32_t v = byte(i) << 16 | byte(i + 1) << 8;
    out += table[v >> 18 & 63];
    out += table[v >> 12 & 63];
    out += table[v >> 6 & 63];
    out += '=';
  }
  return out;
}

template <typename T>
void append_bytes(std::string& buffer, const T* data, std::size_t count) {
  buffer.append(reinterpret_cast<const char*>(data), count * sizeof(T));
}

/// The page's data files: data/NAME.js, each one call seqsimChunk(NAME, META, BASE64) that the
/// page's loader answers (a script element loads from file:// where fetch() may not).
class ChunkWriter {
 public:
  explicit ChunkWriter(fs::path directory) : directory_(std::move(directory)) {}
  void write(const std::string& name, const json& meta, const std::string& binary) {
    std::string text = "seqsimChunk(" + json(name).dump() + ", " + meta.dump() + ", \"" + base64(binary) + "\");\n";
    bytes_ += text.size();
    write_file_atomically((directory_ / (name + ".js")).string(), text);
  }
  std::size_t bytes() const { return bytes_; }

 private:
  fs::path directory_;
  std::size_t bytes_ = 0;
};

/// three.js as Debian's libjs-three installs it: the classic (non-module) build, which loads
/// from file://, and its orbit controls.
fs::path three_js(const std::string& directory) {
  const fs::path root(directory);
  if (!fs::exists(root / "build" / "three.min.js") || !fs::exists(root / "examples" / "js" / "controls" / "OrbitControls.js"))
    throw Error("the page needs three.js, not found in " + root.string() +
                " (apt-get install libjs-three, or set SEQSIM_THREE_DIR to a folder with build/three.min.js and "
                "examples/js/controls/OrbitControls.js)");
  return root;
}

std::optional<json> read_json(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  json document = json::parse(in, nullptr, false);
  if (document.is_discarded()) throw InputError(path.string(), 0, "not valid JSON");
  return document;
}

/// Runs \p read on the contents of \p path; a field of an unexpected type or value (nlohmann's
/// type errors, a number that does not parse) becomes an InputError naming the file.
template <typename Read>
auto reading(const fs::path& path, Read read) {
  try {
    return read();
  } catch (const json::exception& error) {
    throw InputError(path.string(), 0, std::string("unexpected contents: ") + error.what());
  } catch (const std::invalid_argument& error) {
    throw InputError(path.string(), 0, std::string("a number that does not parse (") + error.what() + ")");
  } catch (const std::out_of_range& error) {
    throw InputError(path.string(), 0, std::string("a field out of range (") + error.what() + ")");
  }
}

/// Whether \p value is a matrix row of a run of \p n rows.
bool is_row(const json& value, std::size_t n) {
  return value.is_number_integer() && value.get<long long>() >= 0 && static_cast<std::size_t>(value.get<long long>()) < n;
}

/// About \p limit points of a ROC curve (fpr, tpr), the first and last kept.
json roc_points(const fs::path& csv_path, std::size_t limit) {
  const CsvTable table = read_csv(csv_path.string());
  const auto column = [&](const std::string& name) {
    const auto it = std::find(table.header.begin(), table.header.end(), name);
    if (it == table.header.end()) throw InputError(csv_path.string(), 1, "no column " + name);
    return static_cast<std::size_t>(it - table.header.begin());
  };
  const std::size_t fpr = column("fpr"), tpr = column("tpr");
  const auto number = [&](std::size_t record, std::size_t field) {
    const auto& fields = table.records[record].fields;
    try {
      return std::stod(fields.at(field));
    } catch (const std::exception&) {
      throw InputError(csv_path.string(), table.records[record].line, "a rate that is not a number");
    }
  };
  json points = json::array();
  const std::size_t n = table.records.size();
  if (n == 0) return points;
  const std::size_t step = std::max<std::size_t>(1, (n + limit - 1) / limit);
  for (std::size_t k = 0; k < n; k += step) points.push_back({number(k, fpr), number(k, tpr)});
  if ((n - 1) % step != 0) points.push_back({number(n - 1, fpr), number(n - 1, tpr)});
  return points;
}

/// Frames quantised to 16 bits per coordinate within their box, packed into data chunks of
/// about four megabytes; faces once when every frame has the first frame's connectivity.
class GeometryWriter {
 public:
  GeometryWriter(ChunkWriter& chunks, int max_vertices) : chunks_(chunks), max_vertices_(max_vertices) {}

  void add(int row, const TriangleSoup& frame) {
    const TriangleSoup* shown = &frame;
    TriangleSoup own;
    bool shared = false;
    if (!reference_) {
      reference_ = true;
      reference_vertices_ = frame.V.rows();
      reference_faces_ = frame.F;
      Faces shared_faces = frame.F;
      if (max_vertices_ > 0 && frame.V.rows() > max_vertices_) {
        // The same input vertices and faces for every frame of this connectivity.
        shared_faces = seqsim::decimated(frame, max_vertices_, &kept_).F;
        decimated_ = true;
      }
      std::string faces;
      append_bytes(faces, shared_faces.data(), static_cast<std::size_t>(shared_faces.size()));
      chunks_.write("faces", {{"faces", shared_faces.rows()}}, faces);
      shared = true;
    } else if (frame.V.rows() == reference_vertices_ && frame.F.rows() == reference_faces_.rows() &&
               frame.F == reference_faces_) {
      shared = true;
    } else {
      all_shared_ = false;
      if (max_vertices_ > 0 && frame.V.rows() > max_vertices_) {
        own = seqsim::decimated(frame, max_vertices_);
        shown = &own;
        decimated_ = true;
      }
    }
    Vertices positions;
    if (shared && !kept_.empty()) {
      positions.resize(static_cast<Eigen::Index>(kept_.size()), 3);
      for (std::size_t v = 0; v < kept_.size(); ++v) positions.row(static_cast<Eigen::Index>(v)) = frame.V.row(kept_[v]);
    } else {
      positions = shown->V;
    }
    if (first_vertices_ == 0) first_vertices_ = static_cast<std::size_t>(positions.rows());
    const Eigen::RowVector3d low = positions.colwise().minCoeff(), high = positions.colwise().maxCoeff();
    const Eigen::RowVector3d size = (high - low).cwiseMax(1e-30);
    json meta = {{"row", row},
                 {"vertices", positions.rows()},
                 {"min", {low(0), low(1), low(2)}},
                 {"size", {size(0), size(1), size(2)}},
                 {"positions", buffer_.size()}};
    std::vector<std::uint16_t> quantised(static_cast<std::size_t>(positions.size()));
    for (Eigen::Index v = 0; v < positions.rows(); ++v)
      for (int c = 0; c < 3; ++c)
        quantised[static_cast<std::size_t>(3 * v + c)] =
            static_cast<std::uint16_t>(std::lround(std::clamp((positions(v, c) - low(c)) / size(c), 0.0, 1.0) * 65535.0));
    append_bytes(buffer_, quantised.data(), quantised.size());
    while (buffer_.size() % 4 != 0) buffer_ += '\0';
    if (shared) {
      meta["faces"] = nullptr;  // the shared list
    } else {
      meta["faces"] = buffer_.size();
      meta["face_count"] = shown->F.rows();
      append_bytes(buffer_, shown->F.data(), static_cast<std::size_t>(shown->F.size()));
    }
    frames_.push_back(meta);
    if (buffer_.size() >= chunk_bytes) flush();
  }

  /// Writes the last chunk; returns the manifest's geometry entry.
  json finish() {
    flush();
    return {{"chunks", chunk_names_},
            {"frame_chunk", frame_chunk_},
            {"shared_faces", all_shared_},
            {"decimated", decimated_},
            {"source_vertices", reference_vertices_}};
  }
  std::size_t first_vertices() const { return first_vertices_; }
  bool all_shared() const { return all_shared_; }
  bool decimated() const { return decimated_; }

 private:
  static constexpr std::size_t chunk_bytes = 4u << 20;

  void flush() {
    if (frames_.empty()) return;
    const std::string name = "frames-" + std::to_string(chunk_names_.size());
    for (const json& frame : frames_) frame_chunk_[std::to_string(frame["row"].get<int>())] = chunk_names_.size();
    chunks_.write(name, {{"frames", frames_}}, buffer_);
    chunk_names_.push_back(name);
    frames_ = json::array();
    buffer_.clear();
  }

  ChunkWriter& chunks_;
  int max_vertices_;
  bool reference_ = false, all_shared_ = true, decimated_ = false;
  Eigen::Index reference_vertices_ = 0;
  Faces reference_faces_;
  std::vector<int> kept_;
  std::size_t first_vertices_ = 0;
  std::string buffer_;
  json frames_ = json::array();
  json chunk_names_ = json::array();
  json frame_chunk_ = json::object();
};


/// The playlists `seqsim path` wrote into the run directory (NAME.json with output frames).
json playlists(const fs::path& directory, const RunIndex& run) {
  json list = json::array();
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(directory))
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  // A playlist names blended frames by clip and frame: their rows, looked up once.
  std::map<std::pair<std::string, int>, int> row_of;
  for (std::size_t row = 0; row < run.rows(); ++row)
    row_of.emplace(std::make_pair(run.frame_of_row(row).clip, run.frame_of_row(row).frame_in_clip), static_cast<int>(row));
  const auto is_matrix = [](const json& m) {
    if (!m.is_array() || m.size() < 3) return false;
    for (std::size_t r = 0; r < 3; ++r) {
      if (!m[r].is_array() || m[r].size() < 4) return false;
      for (std::size_t c = 0; c < 4; ++c)
        if (!m[r][c].is_number()) return false;
    }
    return true;
  };
  for (const fs::path& file : files) {
    const std::optional<json> document = read_json(file);
    if (!document || !document->is_object() || !document->contains("frames") || !(*document)["frames"].is_array())
      continue;
    const json& frames = (*document)["frames"];
    if (frames.empty() || !frames.front().is_object() || !frames.front().contains("output_frame")) continue;
    // A playlist of `seqsim path`: every frame must be a row of this run.
    json entries = reading(file, [&] {
      json list = json::array();
      for (const json& f : frames) {
        if (!f.is_object() || !is_row(f.value("row", json()), run.rows()))
          throw InputError(file.string(), 0, "a playlist frame that is not a row of this run (" +
                                                 (f.is_object() ? f.value("row", json()).dump() : f.dump()) + ")");
        const json weight = f.value("blend_weight", json(1.0));
        json entry = {{"row", f["row"]}, {"weight", weight.is_number() ? weight.get<double>() : 1.0},
                      {"via_transition", f.value("via_transition", json(false)).is_boolean() && f["via_transition"].get<bool>()}};
        if (f.contains("blend_from_clip") && f["blend_from_clip"].is_string() && f.contains("blend_from_frame") &&
            f["blend_from_frame"].is_number_integer()) {
          const auto from = row_of.find({f["blend_from_clip"].get<std::string>(), f["blend_from_frame"].get<int>()});
          if (from != row_of.end()) entry["blend_from"] = from->second;
        }
        if (!entry.contains("blend_from")) entry["weight"] = 1.0;  // nothing to fade from
        if (f.contains("placement") && f["placement"].is_object() && is_matrix(f["placement"].value("matrix", json())))
          entry["matrix"] = f["placement"]["matrix"];
        if (f.contains("blend_from_placement") && f["blend_from_placement"].is_object() &&
            is_matrix(f["blend_from_placement"].value("matrix", json())))
          entry["blend_matrix"] = f["blend_from_placement"]["matrix"];
        list.push_back(entry);
      }
      return list;
    });
    list.push_back({{"name", file.stem().string()}, {"frames", entries}});
  }
  return list;
}

/// Rows per chunk of an N x N matrix: about 16 MB of float32 a chunk (a browser's strings, and
/// so one chunk's base64 text, have a length limit of a few hundred megabytes).
std::size_t matrix_chunk_rows(std::size_t n) { return std::max<std::size_t>(1, (4u << 20) / std::max<std::size_t>(1, n)); }

json matrix_chunk_names(const std::string& name, std::size_t n) {
  json names = json::array();
  const std::size_t rows = matrix_chunk_rows(n);
  for (std::size_t first = 0, part = 0; first < n; first += rows, ++part) names.push_back(name + "-" + std::to_string(part));
  return names;
}

/// \p matrix as chunks NAME-0, NAME-1, ... of matrix_chunk_rows(N) rows each (float32, rows first).
void write_matrix_chunks(ChunkWriter& chunks, const std::string& name, const MatrixXfRowMajor& matrix) {
  const std::size_t n = static_cast<std::size_t>(matrix.rows()), rows = matrix_chunk_rows(n);
  for (std::size_t first = 0, part = 0; first < n; first += rows, ++part) {
    const std::size_t count = std::min(rows, n - first);
    std::string bytes;
    append_bytes(bytes, matrix.data() + first * n, count * n);
    chunks.write(name + "-" + std::to_string(part), {{"first_row", first}, {"rows", count}}, bytes);
  }
}

}  // namespace

ViewSummary write_view_page(const std::string& run_directory, const ViewOptions& options) {
  const fs::path assets(options.assets_directory);
  for (const char* file : {"index.html", "viewer.js", "viewer.css"})
    if (!fs::exists(assets / file)) throw Error("the viewer's file " + (assets / file).string() + " is missing");
  const fs::path three = three_js(options.three_directory);
  const RunIndex index = read_run_index(run_directory);
  const std::size_t n = index.rows();
  const bool neighbor_lists = !index.descriptors.empty() && index.descriptors.front().matrix.empty();
  if (n == 0) throw InputError(index.frames_csv_path, 0, "the run has no frame with a matrix row: nothing to show");
  if (!neighbor_lists && n > view_max_dense_rows)
    throw OptionError("the page holds a dense run's matrices in the browser's memory, up to " +
                      std::to_string(view_max_dense_rows) + " frames; this run has " + std::to_string(n) +
                      ": view a --neighbors run of it");
  const fs::path directory(run_directory);
  const fs::path final_path = directory / "view";
  // Folders an interrupted page left behind, then this one's.
  for (const auto& entry : fs::directory_iterator(directory))
    if (entry.is_directory() && entry.path().filename().string().rfind(".view-partial-", 0) == 0) fs::remove_all(entry.path());
  const fs::path partial = directory / (".view-partial-" + std::to_string(::getpid()));
  fs::create_directories(partial / "data");
  fs::create_directories(partial / "lib");
  // A failure part way leaves any earlier page as it was and no partial folder.
  struct RemoveOnFailure {
    fs::path path;
    bool armed = true;
    ~RemoveOnFailure() {
      std::error_code ec;
      if (armed) fs::remove_all(path, ec);
    }
  } cleanup{partial};
  ChunkWriter chunks(partial / "data");
  json manifest;
  manifest["run"] = fs::weakly_canonical(fs::absolute(directory)).filename().string();
  manifest["neighbor_lists"] = neighbor_lists;

  // Clips in order of their first row, as the transitions' clip layout numbers them.
  std::vector<std::string> clip_names;
  json frames = json::array();
  std::vector<std::string> paths;
  for (std::size_t row = 0; row < n; ++row) {
    const RunFrame& frame = index.frame_of_row(row);
    auto clip = std::find(clip_names.begin(), clip_names.end(), frame.clip);
    if (clip == clip_names.end()) clip = clip_names.insert(clip_names.end(), frame.clip);
    paths.push_back(index.frame_path(frame));
    frames.push_back({{"clip", clip - clip_names.begin()},
                      {"frame", frame.frame_in_clip},
                      {"name", fs::path(paths.back()).filename().string()}});
  }
  manifest["clips"] = clip_names;
  manifest["frames"] = frames;

  // Evaluation: each descriptor's AUC / AP and ROC curve, the ground truth matrix.
  std::map<std::string, json> scores;
  manifest["groundtruth"] = nullptr;
  if (const auto eval = read_json(directory / "eval.json"); eval && eval->is_object()) reading(directory / "eval.json", [&] {
    if (eval->contains("descriptors") && (*eval)["descriptors"].is_array())
      for (const json& d : (*eval)["descriptors"]) {
        if (!d.is_object() || !d.contains("name") || !d["name"].is_string()) continue;
        json score = json::object();
        if (d.contains("roc") && d["roc"].is_array())
          for (const json& r : d["roc"])
            if (r.is_object() && r.value("clip", json()).is_null()) {
              score["auc"] = r.value("auc", json());
              score["ap"] = r.value("average_precision", json());
            }
        if (d.contains("roc_curve") && d["roc_curve"].is_string() && fs::exists(directory / d["roc_curve"].get<std::string>()))
          score["roc"] = roc_points(directory / d["roc_curve"].get<std::string>(), 400);
        scores[d["name"].get<std::string>()] = score;
      }
    const json truth = (*eval).value("groundtruth", json());
    if (truth.is_object() && truth.value("available", json(false)) == json(true) && truth.contains("matrix") &&
        truth["matrix"].is_string() && truth.value("threshold", json()).is_number() &&
        fs::exists(directory / truth["matrix"].get<std::string>())) {
      const MatrixXfRowMajor g = read_npy((directory / truth["matrix"].get<std::string>()).string());
      if (static_cast<std::size_t>(g.rows()) == n && static_cast<std::size_t>(g.cols()) == n) {
        write_matrix_chunks(chunks, "groundtruth", g);
        manifest["groundtruth"] = {{"chunks", matrix_chunk_names("groundtruth", n)}, {"threshold", truth["threshold"]}};
      }
    }
  });

  json descriptors = json::array();
  for (std::size_t d = 0; d < index.descriptors.size(); ++d) {
    const std::string& name = index.descriptors[d].name;
    json entry = {{"name", name}, {"metric", index.descriptors[d].metric}};
    if (neighbor_lists) {
      const RunNeighbors lists = read_run_neighbors(index, d);
      std::string binary;
      append_bytes(binary, lists.rows.data(), static_cast<std::size_t>(lists.rows.size()));
      append_bytes(binary, lists.distances.data(), static_cast<std::size_t>(lists.distances.size()));
      const std::string chunk = "neighbors-" + std::to_string(d);
      chunks.write(chunk, {{"k", lists.rows.cols()}}, binary);
      entry["neighbors"] = chunk;
    } else {
      const std::string chunk = "matrix-" + std::to_string(d);
      write_matrix_chunks(chunks, chunk, read_run_matrix(index, d));
      entry["matrix"] = matrix_chunk_names(chunk, n);
    }
    if (const auto it = scores.find(name); it != scores.end()) entry.update(it->second);
    descriptors.push_back(entry);
  }
  manifest["descriptors"] = descriptors;

  manifest["transitions"] = nullptr;
  if (const auto t = read_json(directory / "transitions.json"); t && t->is_object()) {
    const fs::path path = directory / "transitions.json";
    manifest["transitions"] = reading(path, [&] {
      json list = json::array();
      for (const json& tr : t->value("transitions", json::array())) {
        if (!tr.is_object() || !is_row(tr.value("from_row", json()), n) || !is_row(tr.value("to_row", json()), n) ||
            !tr.value("cost", json()).is_number())
          throw InputError(path.string(), 0, "a transition without the rows and cost of this run: " + tr.dump());
        list.push_back({{"from", tr["from_row"]}, {"to", tr["to_row"]}, {"cost", tr["cost"]},
                        {"in_graph", tr.value("in_graph", json(false)) == json(true)},
                        {"blend_frames", tr.value("blend_frames", 0)}});
      }
      json drivers = json::array();
      for (const json& d : t->value("descriptors", json::array())) drivers.push_back(d.value("name", std::string()));
      return json{{"descriptors", drivers},
                  {"threshold", t->value("threshold_used", 0.0)},
                  {"half_window", t->value("half_window_frames", 0)},
                  {"min_gap", t->value("min_gap_frames", 1)},
                  {"list", list},
                  {"motion_graph", t->value("motion_graph", json::object())}};
    });
  }
  manifest["playlists"] = playlists(directory, index);

  GeometryWriter geometry(chunks, options.max_vertices);
  ProgressLine progress(options.show_progress, n);
  for (std::size_t row = 0; row < n; ++row) {
    geometry.add(static_cast<int>(row), read_mesh(paths[row]).mesh);
    progress.update(row + 1, 0);
  }
  progress.finish();
  manifest["geometry"] = geometry.finish();
  if (index.up) manifest["up"] = axis_name(*index.up);

  write_file_atomically((partial / "data" / "manifest.js").string(), "seqsimManifest(" + manifest.dump() + ");\n");
  for (const char* file : {"index.html", "viewer.js", "viewer.css"}) fs::copy_file(assets / file, partial / file);
  fs::copy_file(three / "build" / "three.min.js", partial / "lib" / "three.min.js");
  fs::copy_file(three / "examples" / "js" / "controls" / "OrbitControls.js", partial / "lib" / "OrbitControls.js");
  // Replace an earlier page only now that this one is complete.
  fs::remove_all(final_path);
  fs::rename(partial, final_path);
  cleanup.armed = false;

  ViewSummary summary;
  summary.index_html = (final_path / "index.html").string();
  summary.frames = n;
  summary.vertices = geometry.first_vertices();
  summary.shared_faces = geometry.all_shared();
  summary.decimated = geometry.decimated();
  summary.bytes = chunks.bytes();
  return summary;
}

}  // namespace seqsim
