// seqsim._seqsim: the compiled part of the Python package (python/seqsim/__init__.py wraps it).
// Thin: it converts numpy arrays and Python values to the library's types and back, runs the
// pipeline with the GIL released, and turns the library's exceptions into seqsim.Error's
// subclasses. docs/python.md documents the API.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <future>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/descriptors/registry.hpp"
#include "seqsim/evaluation/groundtruth.hpp"
#include "seqsim/evaluation/roc.hpp"
#include "seqsim/evaluation/run_evaluation.hpp"
#include "seqsim/io/frame_list.hpp"
#include "seqsim/io/mesh_reader.hpp"
#include "seqsim/output/eval_outputs.hpp"
#include "seqsim/output/run_features.hpp"
#include "seqsim/output/run_outputs.hpp"
#include "seqsim/pipeline/run.hpp"
#include "seqsim/sequences/synthetic_sequence.hpp"
#include "seqsim/transitions/run_transitions.hpp"
#include "seqsim/version.hpp"

namespace py = pybind11;
using namespace seqsim;

namespace {

// ---- errors -----------------------------------------------------------------------------

PyObject* error_type = nullptr;
PyObject* input_error_type = nullptr;
PyObject* option_error_type = nullptr;
PyObject* numerical_error_type = nullptr;
PyObject* output_error_type = nullptr;

PyObject* new_exception(py::module_& m, const char* name, PyObject* bases, const char* doc) {
  const std::string qualified = std::string("seqsim.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases, nullptr);
  if (type == nullptr) throw py::error_already_set();
  m.add_object(name, py::handle(type));
  return type;
}

void raise(PyObject* type, const std::exception& error) { PyErr_SetString(type, error.what()); }

void translate(std::exception_ptr pointer) {
  try {
    if (pointer) std::rethrow_exception(pointer);
  } catch (const InputError& error) {
    py::object instance = py::reinterpret_steal<py::object>(PyObject_CallFunction(input_error_type, "s", error.what()));
    if (!instance) throw py::error_already_set();
    instance.attr("path") = error.path();
    instance.attr("line") = error.line() == 0 ? py::object(py::none()) : py::object(py::int_(error.line()));
    PyErr_SetObject(input_error_type, instance.ptr());
  } catch (const OptionError& error) {
    raise(option_error_type, error);
  } catch (const NumericalError& error) {
    raise(numerical_error_type, error);
  } catch (const OutputError& error) {
    raise(output_error_type, error);
  } catch (const Error& error) {
    raise(error_type, error);
  }
}

// ---- arrays -----------------------------------------------------------------------------

/// A frame from numpy arrays: V (n x 3, any real dtype, any layout), F (m x 3, any integer dtype).
/// Checked like a file's contents, then cleaned like one (unreferenced vertices, degenerate and
/// duplicate faces dropped). \p name names the frame in errors.
LoadedMesh mesh_from_arrays(const py::handle& vertices, const py::handle& faces, const std::string& name) {
  const auto V = py::array_t<double, py::array::forcecast>::ensure(vertices);
  if (!V || V.ndim() != 2 || V.shape(1) != 3)
    throw InputError(name, 0, "vertices must be an array of shape (n, 3) of real numbers");
  const py::array F_any = py::array::ensure(faces);
  if (!F_any || F_any.ndim() != 2 || F_any.shape(1) != 3 || (F_any.dtype().kind() != 'i' && F_any.dtype().kind() != 'u'))
    throw InputError(name, 0, "faces must be an array of shape (m, 3) of integers");
  const auto F = py::array_t<long long, py::array::forcecast>::ensure(F_any);
  LoadedMesh loaded;
  const auto v = V.unchecked<2>();
  const auto f = F.unchecked<2>();
  loaded.mesh.V.resize(v.shape(0), 3);
  for (py::ssize_t i = 0; i < v.shape(0); ++i)
    for (int c = 0; c < 3; ++c) {
      const double x = v(i, c);
      if (!std::isfinite(x))
        throw InputError(name, 0, "vertex " + std::to_string(i) + " has a non-finite coordinate");
      loaded.mesh.V(i, c) = x;
    }
  loaded.mesh.F.resize(f.shape(0), 3);
  for (py::ssize_t t = 0; t < f.shape(0); ++t)
    for (int c = 0; c < 3; ++c) {
      const long long index = f(t, c);
      if (index < 0 || index >= v.shape(0))
        throw InputError(name, 0, "face " + std::to_string(t) + " refers to vertex " + std::to_string(index) + ", but there are " +
                                      std::to_string(v.shape(0)) + " vertices");
      loaded.mesh.F(t, c) = static_cast<int>(index);
    }
  finish_loaded_mesh(loaded, name);
  return loaded;
}

py::tuple mesh_to_arrays(const TriangleSoup& mesh) {
  py::array_t<double> V({mesh.V.rows(), Eigen::Index{3}});
  std::copy(mesh.V.data(), mesh.V.data() + mesh.V.size(), V.mutable_data());
  py::array_t<int> F({mesh.F.rows(), Eigen::Index{3}});
  std::copy(mesh.F.data(), mesh.F.data() + mesh.F.size(), F.mutable_data());
  return py::make_tuple(V, F);
}

// ---- descriptors ------------------------------------------------------------------------

std::string parameter_text(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::float_>(value)) {
    char text[64];
    std::snprintf(text, sizeof text, "%.17g", value.cast<double>());
    return text;
  }
  if (py::isinstance<py::int_>(value)) return py::str(value).cast<std::string>();
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    std::string joined;
    for (const auto& item : value) joined += (joined.empty() ? "" : ",") + parameter_text(item);
    return joined;
  }
  throw OptionError("a parameter value must be a bool, int, float, str or a list of them, not " +
                    py::str(value.get_type()).cast<std::string>());
}

/// Descriptors by name with \p parameters ({"d2.samples": 1000} or {"d2": {"samples": 1000}})
/// and \p metrics ({"d2": "chi2"}) applied. Unknown names are OptionErrors.
std::vector<std::shared_ptr<Descriptor>> make_descriptors(const std::vector<std::string>& names, const py::dict& parameters,
                                                          const py::dict& metrics) {
  std::vector<std::shared_ptr<Descriptor>> descriptors;
  for (const std::string& name : names) {
    std::shared_ptr<Descriptor> d = make_descriptor(name);
    for (const auto& chosen : descriptors)
      if (chosen->name() == d->name()) throw OptionError("descriptor " + name + " given twice");
    descriptors.push_back(std::move(d));
  }
  auto find = [&](const std::string& name) -> Descriptor& {
    const std::string canonical(make_descriptor(name)->name());
    for (auto& d : descriptors)
      if (d->name() == canonical) return *d;
    throw OptionError("parameters or a metric for " + name + ", which is not among the run's descriptors");
  };
  for (const auto& [key, value] : parameters) {
    const std::string k = py::str(key).cast<std::string>();
    if (py::isinstance<py::dict>(value)) {
      Descriptor& d = find(k);
      for (const auto& [field, v] : value.cast<py::dict>()) d.set_parameter(py::str(field).cast<std::string>(), parameter_text(v));
      continue;
    }
    const auto dot = k.find('.');
    if (dot == std::string::npos)
      throw OptionError("parameter '" + k + "': write NAME.FIELD, or give NAME a dict of fields");
    find(k.substr(0, dot)).set_parameter(k.substr(dot + 1), parameter_text(value));
  }
  for (const auto& [key, value] : metrics) {
    Descriptor& d = find(py::str(key).cast<std::string>());
    if (!d.uses_metric())
      throw OptionError("metric for " + std::string(d.name()) + ": it combines its components' own distances; it takes no metric");
    d.set_metric(parse_metric(py::str(value).cast<std::string>()));
  }
  return descriptors;
}

/// For calls about one descriptor: bare field names ({"samples": 1000}) are that descriptor's.
py::dict own_parameters(const std::string& name, const py::dict& parameters) {
  py::dict out;
  for (const auto& [key, value] : parameters) {
    const std::string k = py::str(key).cast<std::string>();
    if (k.find('.') == std::string::npos && !py::isinstance<py::dict>(value)) out[py::str(name + "." + k)] = value;
    else out[key] = value;
  }
  return out;
}

py::dict descriptor_info(const std::string& name) {
  const std::unique_ptr<Descriptor> d = make_descriptor(name);
  py::list parameters;
  for (const ParameterValue& p : d->parameters()) {
    py::dict entry;
    entry["name"] = p.name;
    entry["default"] = p.default_value;
    entry["constraint"] = p.constraint;
    entry["doc"] = p.doc;
    parameters.append(entry);
  }
  const Invariance inv = d->invariance();
  py::dict invariance;
  invariance["rotation"] = inv.rotation == Invariance::Rotation::any ? "any"
                           : inv.rotation == Invariance::Rotation::about_up_axis ? "about_up_axis"
                                                                                  : "none";
  invariance["translation"] = inv.translation;
  invariance["scale"] = inv.scale;
  py::dict info;
  info["name"] = std::string(d->name());
  info["family"] = std::string(family_of(name).name());
  info["summary"] = std::string(d->summary());
  info["citation"] = std::string(d->citation());
  info["metric"] = d->uses_metric() ? py::object(py::str(std::string(metric_name(d->metric())))) : py::object(py::none());
  info["invariance"] = invariance;
  info["parameters"] = parameters;
  return info;
}

Eigen::VectorXd vector_from(const py::handle& value, const char* what) {
  const auto a = py::array_t<double, py::array::forcecast>::ensure(value);
  if (!a || a.ndim() != 1) throw OptionError(std::string(what) + " must be a one-dimensional array");
  Eigen::VectorXd v(a.shape(0));
  const auto u = a.unchecked<1>();
  for (py::ssize_t i = 0; i < u.shape(0); ++i) v[i] = u(i);
  return v;
}

py::array_t<double> to_numpy(const Eigen::VectorXd& v) {
  py::array_t<double> out(v.size());
  std::copy(v.data(), v.data() + v.size(), out.mutable_data());
  return out;
}

// ---- runs -------------------------------------------------------------------------------

/// A finished run: the pipeline's result and the configuration that made it (run.json needs it).
struct PyRun {
  RunConfig config;
  RunResult result;
  std::map<std::string, LoadedMesh> arrays;  // frames given as arrays, by their names

  std::size_t descriptor_index(const std::string& name) const {
    const std::string canonical(make_descriptor(name)->name());
    for (std::size_t d = 0; d < result.descriptor_names.size(); ++d)
      if (result.descriptor_names[d] == canonical) return d;
    throw OptionError("descriptor " + name + " is not in this run");
  }
  std::size_t matrix_rows() const {
    std::size_t rows = 0;
    for (const FrameRecord& frame : result.frames) rows += frame.matrix_row >= 0;
    return rows;
  }
  /// \throw OptionError for a run with neighbour lists.
  void require_dense(const char* what) const {
    if (config.neighbors > 0)
      throw OptionError(std::string(what) + " needs the dense matrices; this run has neighbour lists (neighbors=" +
                        std::to_string(config.neighbors) + "): use neighbors(name), or run without neighbors");
  }
};

/// A float32 matrix of \p run as a numpy array that shares its memory (read-only; \p owner keeps
/// the run alive).
template <class Matrix>
py::array matrix_view(const Matrix& m, const py::object& owner) {
  using Scalar = typename Matrix::Scalar;
  py::array_t<Scalar> view({m.rows(), m.cols()},
                           {static_cast<py::ssize_t>(sizeof(Scalar) * m.cols()), static_cast<py::ssize_t>(sizeof(Scalar))},
                           m.data(), owner);
  py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return std::move(view);
}

py::list frame_table(const RunResult& result) {
  py::list frames;
  for (const FrameRecord& f : result.frames) {
    py::dict row;
    row["index"] = f.index;
    row["path"] = f.path;
    row["clip"] = f.clip;
    row["frame_in_clip"] = f.frame_in_clip;
    row["status"] = f.status == FrameStatus::Ok ? "ok" : "failed";
    row["message"] = f.message;
    row["matrix_row"] = f.matrix_row;
    row["vertices"] = f.vertices;
    row["faces"] = f.faces;
    row["area"] = f.area;
    py::list failed;
    for (const DescriptorFailure& failure : f.descriptor_failures) failed.append(result.descriptor_names[failure.descriptor]);
    row["failed_descriptors"] = failed;
    frames.append(row);
  }
  return frames;
}

/// The clips of a result's matrix rows.
ClipLayout layout_of(const RunResult& result) {
  std::vector<std::string> clips;
  std::vector<int> numbers;
  for (const FrameRecord& frame : result.frames)
    if (frame.matrix_row >= 0) clips.push_back(frame.clip), numbers.push_back(static_cast<int>(frame.frame_in_clip));
  return ClipLayout::from_rows(clips, numbers);
}

/// The transitions of a result: its matrices' search, or with neighbors=K the search among the
/// candidates it collected (one descriptor, its playback band). \throw OptionError otherwise.
RunTransitions transitions_of(const PyRun& run, const std::string& descriptors, const TransitionParameters& p);

/// Runs the pipeline on \p frames (paths, or (V, F) pairs) with the GIL released. A Ctrl-C
/// (SIGINT seen by Python) stops it cleanly: what finished is kept, and KeyboardInterrupt is
/// raised after the outputs (when \p output is given) are written.
std::shared_ptr<PyRun> run_frames(const py::list& frames, const py::object& clips, const std::vector<std::string>& names,
                                  const py::dict& parameters, const py::dict& metrics, int threads, std::uint64_t seed,
                                  const std::string& up, const std::string& on_error, const std::string& output,
                                  bool transitions, int neighbors, int neighbors_approximate, int fill_holes, int smooth,
                                  const py::object& progress) {
  auto run = std::make_shared<PyRun>();
  RunConfig& config = run->config;
  if (neighbors < 0 || neighbors > 10000) throw OptionError("neighbors must be in [0, 10000], not " + std::to_string(neighbors));
  if (neighbors_approximate != 0 && (neighbors == 0 || neighbors_approximate < neighbors || neighbors_approximate > 10000))
    throw OptionError("neighbors_approximate must be 0 or in [neighbors, 10000] with neighbors > 0, not " +
                      std::to_string(neighbors_approximate));
  config.neighbors = neighbors;
  config.neighbor_candidates = neighbors_approximate;
  config.repair.max_hole_edges = fill_holes;
  config.repair.smoothing_iterations = smooth;
  validate(config.repair, "fill_holes", "smooth");
  if (threads < 0 || threads > 1024) throw OptionError("threads must be in [0, 1024], not " + std::to_string(threads));
  config.threads = threads;
  config.seed = seed;
  config.up_axis = parse_axis(up);
  if (on_error == "fail") config.on_error = OnError::Fail;
  else if (on_error == "skip") config.on_error = OnError::Skip;
  else throw OptionError("on_error must be 'fail' or 'skip', not '" + on_error + "'");
  config.descriptors = make_descriptors(names.empty() ? descriptor_names() : names, parameters, metrics);
  if (neighbors > 0 && transitions) {
    // The transition candidates are collected as the run goes, for the default transition
    // descriptor: for the outputs, and for transitions() and playlist() of the Result.
    std::vector<std::string> chosen_names;
    for (const auto& d : config.descriptors) chosen_names.emplace_back(d->name());
    const std::string chosen = default_transition_descriptors(chosen_names).front().name;
    config.transition_descriptor =
        static_cast<int>(std::find(chosen_names.begin(), chosen_names.end(), chosen) - chosen_names.begin());
    config.transition_min_gap_frames = TransitionParameters{}.min_gap_frames();
  }
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const py::handle frame = frames[k];
    if (py::isinstance<py::str>(frame) || py::hasattr(frame, "__fspath__")) {
      config.frame_paths.push_back(py::str(py::module_::import("os").attr("fspath")(frame)).cast<std::string>());
    } else if (py::isinstance<py::tuple>(frame) && py::len(frame) == 2) {
      const std::string name = "<array " + std::to_string(k) + ">";
      run->arrays.emplace(name, mesh_from_arrays(frame.cast<py::tuple>()[0], frame.cast<py::tuple>()[1], name));
      config.frame_paths.push_back(name);
    } else {
      throw OptionError("frame " + std::to_string(k) + ": expected a path or a (vertices, faces) pair of arrays");
    }
  }
  // A frame's clip: the name given, else its directory ("arrays" for arrays).
  const py::list clip_list = clips.is_none() ? py::list() : py::list(clips);
  if (!clips.is_none() && clip_list.size() != config.frame_paths.size())
    throw OptionError("clips must name one clip per frame: " + std::to_string(clip_list.size()) + " for " +
                      std::to_string(config.frame_paths.size()) + " frames");
  for (std::size_t k = 0; k < config.frame_paths.size(); ++k) {
    const std::string& path = config.frame_paths[k];
    if (!clips.is_none() && !clip_list[k].is_none()) config.frame_clips.push_back(py::str(clip_list[k]).cast<std::string>());
    else config.frame_clips.push_back(run->arrays.count(path) ? "arrays" : default_clip_name(path));
  }
  if (!run->arrays.empty()) {
    const auto* arrays = &run->arrays;
    config.read_frame = [arrays](const std::string& path) {
      const auto it = arrays->find(path);
      return it != arrays->end() ? it->second : read_mesh(path);
    };
  }
  if (!output.empty()) prepare_output_directory(output);

  std::atomic<bool> stop{false};
  config.stop_requested = &stop;
  // Frames described so far, counted on the workers; the progress callback is called from this
  // thread (with the GIL) whenever the count has moved, and once at the end.
  std::atomic<std::size_t> described{0};
  if (!progress.is_none()) config.frame_hook = [&described](const FrameContext&) { ++described; };
  std::size_t reported = 0;
  py::object callback_error;  // an exception the callback raised: the run stops, then it is re-raised
  bool interrupted_by_user = false;
  auto report = [&](std::size_t done) {
    if (progress.is_none() || done == reported || callback_error) return;
    reported = done;
    try {
      progress(done, config.frame_paths.size());
    } catch (py::error_already_set& error) {
      callback_error = py::reinterpret_borrow<py::object>(error.value());
      stop = true;
    }
  };
  {
    py::gil_scoped_release release;
    auto future = std::async(std::launch::async, [&] { return run_sequence(config); });
    while (future.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        PyErr_Clear();  // raised again below, once the run has stopped and its outputs are written
        stop = true;
        interrupted_by_user = true;
      }
      report(described.load());
    }
    run->result = future.get();
  }
  config.stop_requested = nullptr;
  config.frame_hook = nullptr;
  report(described.load());
  if (!output.empty()) {
    write_run_tables(output, run->result);
    const std::size_t rows = run->matrix_rows();
    // The CLI's default search (with neighbors=K among each frame's nearest frames outside its
    // playback band, as its --neighbors run).
    if (transitions && rows >= 2) write_transition_outputs(output, transitions_of(*run, "auto", {}), layout_of(run->result));
    RunProvenance provenance;
    provenance.command_line = "python: seqsim.run(...)";
    provenance.frame_source = "python";
    write_run_json(output, config, run->result, provenance);
  }
  if (callback_error) {
    PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(callback_error.ptr())), callback_error.ptr());
    throw py::error_already_set();
  }
  if (run->result.interrupted && interrupted_by_user) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  return run;
}

// ---- transitions and playlists ----------------------------------------------------------


RunTransitions transitions_of(const PyRun& run, const std::string& descriptors, const TransitionParameters& p) {
  validate(p);
  const auto chosen = descriptors.empty() || descriptors == "auto" ? default_transition_descriptors(run.result.descriptor_names)
                                                                   : parse_transition_descriptors(descriptors);
  if (run.config.neighbors > 0) {
    // Among the candidates the run collected: one descriptor, the run's playback band.
    if (run.config.transition_descriptor < 0)
      throw OptionError("transitions() of a run with neighbors=K needs the run made with transitions=True");
    const Descriptor& descriptor = *run.config.descriptors[static_cast<std::size_t>(run.config.transition_descriptor)];
    if (chosen.size() != 1 || chosen.front().name != descriptor.name())
      throw OptionError("this run has neighbour lists: its transitions are searched with " + std::string(descriptor.name()) +
                        ", the descriptor whose candidates it collected, not '" + descriptors + "'");
    if (p.min_gap_frames() != run.config.transition_min_gap_frames)
      throw OptionError("this run has neighbour lists, collected outside a playback band of " +
                        std::to_string(run.config.transition_min_gap_frames) + " frames: min_gap x fps must give it");
    if (run.matrix_rows() < 2) throw OptionError("transitions need a run of at least two frames");
    return compute_run_transitions_among(std::string(descriptor.name()), transition_candidate_pairs(run.result),
                                         transition_pair_distance(descriptor, run.result), layout_of(run.result), p);
  }
  if (run.result.distances.empty() || run.result.distances.front().rows() < 2)
    throw OptionError("transitions need a run of at least two frames");
  return compute_run_transitions(run.result.descriptor_names, run.result.distances, layout_of(run.result), chosen, p);
}

RunTransitions run_transitions(const PyRun& run, const std::string& descriptors, double fps, double window, double min_gap,
                               double threshold, double factor, int refine_frames) {
  TransitionParameters p;
  p.refine_frames = refine_frames;
  p.fps = fps;
  p.window_seconds = window;
  p.min_gap_seconds = min_gap;
  p.threshold = threshold;
  p.threshold_factor = factor;
  return transitions_of(run, descriptors, p);
}

py::dict row_dict(const ClipLayout& layout, int row) {
  py::dict d;
  d["row"] = row;
  d["clip"] = layout.clip_names[static_cast<std::size_t>(layout.clip_of_row[static_cast<std::size_t>(row)])];
  d["frame"] = layout.frame_of_row[static_cast<std::size_t>(row)];
  return d;
}

py::list transitions_list(const RunTransitions& t, const ClipLayout& layout) {
  py::list out;
  for (const Transition& tr : t.search.transitions) {
    bool in_graph = false;
    for (const Transition& g : t.graph.transitions) in_graph = in_graph || (g.from == tr.from && g.to == tr.to);
    py::dict d;
    d["from"] = row_dict(layout, tr.from);
    d["to"] = row_dict(layout, tr.to);
    d["cost"] = tr.cost;
    d["blend_frames"] = tr.blend_frames;
    d["in_graph"] = in_graph;
    if (tr.search_from >= 0) {
      d["search_from"] = row_dict(layout, tr.search_from);
      d["search_to"] = row_dict(layout, tr.search_to);
      d["frame_cost"] = tr.frame_cost;
    }
    out.append(d);
  }
  return out;
}

py::list playlist_list(const std::vector<PlaylistEntry>& playlist, const ClipLayout& layout) {
  py::list out;
  for (const PlaylistEntry& e : playlist) {
    py::dict d = row_dict(layout, e.row);
    d["via_transition"] = e.via_transition;
    d["blend_from_row"] = e.blend_from_row >= 0 ? py::object(py::int_(e.blend_from_row)) : py::object(py::none());
    d["blend_weight"] = e.blend_weight;
    out.append(d);
  }
  return out;
}

// ---- evaluation -------------------------------------------------------------------------

Eigen::MatrixXd square_matrix(const py::handle& value, const char* what) {
  const auto a = py::array_t<double, py::array::forcecast>::ensure(value);
  if (!a || a.ndim() != 2 || a.shape(0) != a.shape(1)) throw OptionError(std::string(what) + " must be a square matrix");
  Eigen::MatrixXd m(a.shape(0), a.shape(1));
  const auto u = a.unchecked<2>();
  for (py::ssize_t i = 0; i < u.shape(0); ++i)
    for (py::ssize_t j = 0; j < u.shape(1); ++j) m(i, j) = u(i, j);
  return m;
}

py::dict roc_dict(const RocCurve& curve, std::size_t missing) {
  const RocSummary summary = summarize(curve);
  py::dict out;
  out["auc"] = summary.auc;
  out["average_precision"] = summary.average_precision;
  out["tpr_at_fpr_5"] = summary.tpr_at_fpr_5;
  out["tpr_at_fpr_10"] = summary.tpr_at_fpr_10;
  out["equal_error_rate"] = summary.equal_error_rate;
  out["pairs"] = summary.pairs;
  out["truly_similar_pairs"] = summary.truly_similar;
  out["missing_pairs"] = missing;
  py::array_t<double> fpr(curve.points.size()), tpr(curve.points.size()), threshold(curve.points.size());
  for (std::size_t k = 0; k < curve.points.size(); ++k) {
    fpr.mutable_at(k) = curve.points[k].fpr;
    tpr.mutable_at(k) = curve.points[k].tpr;
    threshold.mutable_at(k) = curve.points[k].threshold;
  }
  out["fpr"] = fpr;
  out["tpr"] = tpr;
  out["threshold"] = threshold;
  return out;
}

/// Ground truth of frames with vertex correspondence (paths or (V, F) pairs): the registered
/// Hausdorff matrix and the truly similar pairs, as `seqsim eval` computes them.
py::dict ground_truth(const py::list& frames, const std::string& up, const py::object& threshold, double ratio) {
  std::vector<TriangleSoup> meshes;
  std::vector<std::string> labels;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const py::handle frame = frames[k];
    if (py::isinstance<py::tuple>(frame) && py::len(frame) == 2) {
      labels.push_back("<array " + std::to_string(k) + ">");
      meshes.push_back(mesh_from_arrays(frame.cast<py::tuple>()[0], frame.cast<py::tuple>()[1], labels.back()).mesh);
    } else {
      labels.push_back(py::str(py::module_::import("os").attr("fspath")(frame)).cast<std::string>());
      meshes.push_back(read_mesh(labels.back()).mesh);
    }
  }
  if (meshes.size() < 2) throw OptionError("ground truth needs at least two frames");
  require_shared_topology(meshes, labels);
  const Axis axis = parse_axis(up);
  const double height = height_along(meshes.front().V, axis);
  if (!(height > 0.0)) throw NumericalError("the first frame has no extent along the up axis " + up);
  const double limit = threshold.is_none() ? ratio * height : threshold.cast<double>();
  if (!(limit > 0.0) || !std::isfinite(limit)) throw OptionError("the similarity threshold must be positive and finite");
  std::vector<Vertices> vertices;
  for (const auto& mesh : meshes) vertices.push_back(mesh.V);
  Eigen::MatrixXd hausdorff;
  {
    py::gil_scoped_release release;
    hausdorff = registered_hausdorff_matrix(vertices);
  }
  const SimilarityMask similar = truly_similar(hausdorff, limit);
  py::array_t<double> h({hausdorff.rows(), hausdorff.cols()});
  py::array_t<bool> t({hausdorff.rows(), hausdorff.cols()});
  for (Eigen::Index i = 0; i < hausdorff.rows(); ++i)
    for (Eigen::Index j = 0; j < hausdorff.cols(); ++j) {
      h.mutable_at(i, j) = hausdorff(i, j);
      t.mutable_at(i, j) = similar(i, j);
    }
  py::dict out;
  out["hausdorff"] = h;
  out["truly_similar"] = t;
  out["threshold"] = limit;
  out["height"] = height;
  return out;
}

}  // namespace

PYBIND11_MODULE(_seqsim, m) {
  m.doc() = "seqsim's compiled core; use the seqsim package, which wraps it (docs/python.md).";
  m.attr("__version__") = version_string;

  error_type = new_exception(m, "Error", PyExc_Exception, "Base of every error seqsim raises.");
  // Each subclass is also the builtin exception a Python caller would catch for it.
  const auto subclass = [&m](const char* name, PyObject* builtin, const char* doc) {
    PyObject* bases = PyTuple_Pack(2, error_type, builtin);
    PyObject* type = new_exception(m, name, bases, doc);
    Py_DECREF(bases);
    return type;
  };
  input_error_type = subclass("InputError", PyExc_ValueError,
                              "A bad input file or array: .path names it, .line is the 1-based line or None.");
  option_error_type = subclass("OptionError", PyExc_ValueError, "A bad option, parameter, name or value.");
  numerical_error_type =
      subclass("NumericalError", PyExc_ArithmeticError, "A frame that admits no meaningful value of a descriptor.");
  output_error_type =
      subclass("OutputError", PyExc_OSError, "An output that cannot be written (the reason is in the message).");
  py::register_exception_translator(translate);

  m.def(
      "read_mesh",
      [](const std::string& path) {
        LoadedMesh loaded;
        {
          py::gil_scoped_release release;
          loaded = read_mesh(path);
        }
        return mesh_to_arrays(loaded.mesh);
      },
      py::arg("path"),
      "Reads an OBJ, OFF or PLY file as seqsim does: (V, F), float64 (n, 3) and int32 (m, 3), after "
      "dropping unreferenced vertices and degenerate or duplicate faces.");
  m.def("descriptor_names", &descriptor_names, "Every descriptor's name, family by family.");
  m.def("descriptor_info", &descriptor_info, py::arg("name"),
        "A descriptor's family, summary, citation, default metric, claimed invariances and parameters "
        "(name, default, constraint, doc).");
  m.def(
      "describe",
      [](const std::string& name, const py::handle& vertices, const py::handle& faces, const py::dict& parameters,
         std::uint64_t seed, const std::string& up) {
        const LoadedMesh loaded = mesh_from_arrays(vertices, faces, "<array>");
        const auto descriptors = make_descriptors({name}, own_parameters(name, parameters), py::dict());
        Eigen::VectorXd v;
        {
          py::gil_scoped_release release;
          if (!(face_areas(loaded.mesh).sum() > 0.0)) throw InputError("<array>", 0, "the surface has zero area");
          const auto run = RunContext::from_first_frame(loaded.mesh, parse_axis(up));
          const FrameContext frame(loaded.mesh, 0, frame_seed(seed), run);
          v = descriptors.front()->compute(frame);
        }
        return to_numpy(v);
      },
      py::arg("name"), py::arg("vertices"), py::arg("faces"), py::arg("parameters") = py::dict(), py::arg("seed") = 1,
      py::arg("up") = "y",
      "The descriptor vector (float64) of one frame, taken as the first frame of a run of its own "
      "(parameters: {\"samples\": 1000} or {\"d2.samples\": 1000}) "
      "(the run's units, dictionaries and templates come from it): the first row a run would give.");
  m.def(
      "distance",
      [](const std::string& name, const py::handle& a, const py::handle& b, const py::dict& parameters,
         const std::string& metric) {
        py::dict metrics;
        if (!metric.empty()) metrics[py::str(name)] = metric;
        const auto descriptors = make_descriptors({name}, own_parameters(name, parameters), metrics);
        const Eigen::VectorXd va = vector_from(a, "a"), vb = vector_from(b, "b");
        if (va.size() != vb.size())
          throw OptionError("the two vectors differ in length: " + std::to_string(va.size()) + " and " + std::to_string(vb.size()));
        py::gil_scoped_release release;
        return descriptors.front()->distance(va, vb);
      },
      py::arg("name"), py::arg("a"), py::arg("b"), py::arg("parameters") = py::dict(), py::arg("metric") = "",
      "The distance between two descriptor vectors under the descriptor's metric (rotation search included).");

  m.def(
      "generate",
      [](const std::string& motion, int frames, int vertices, const std::string& body, std::uint64_t seed, double height,
         const std::string& output) -> py::object {
        SyntheticSequenceParameters p;
        p.motion = motion;
        p.frames = frames;
        p.target_vertices = vertices;
        p.body = body;
        p.seed = seed;
        p.height = height;
        std::unique_ptr<SyntheticSequence> sequence;
        std::vector<std::string> paths;
        {
          py::gil_scoped_release release;
          sequence = std::make_unique<SyntheticSequence>(p);
          if (!output.empty()) paths = write_sequence(*sequence, output);
        }
        if (!output.empty()) return py::cast(paths);
        py::list meshes;
        for (int k = 0; k < sequence->frame_count(); ++k) meshes.append(mesh_to_arrays(sequence->frame(k)));
        return std::move(meshes);
      },
      py::arg("motion") = "run-circle", py::arg("frames") = 150, py::arg("vertices") = 20000, py::arg("body") = "default",
      py::arg("seed") = 1, py::arg("height") = 1.70, py::arg("output") = "",
      "A synthetic sequence of the procedural humanoid, as `seqsim generate` makes it: with output, the "
      "frame files written there (their paths); without, a list of (V, F) arrays. Every frame shares one "
      "set of vertices and faces.");

  py::class_<PyRun, std::shared_ptr<PyRun>>(m, "Result", "A finished run, as the pipeline left it.")
      .def_property_readonly("descriptor_names", [](const PyRun& r) { return r.result.descriptor_names; })
      .def_property_readonly("frames", [](const PyRun& r) { return frame_table(r.result); },
                             "One dict per input frame: path, clip, status, matrix_row, ...")
      .def_property_readonly("rows", [](const PyRun& r) { return r.matrix_rows(); },
                             "Frames described: the rows of the matrices, or of the neighbour lists")
      .def_property_readonly("interrupted", [](const PyRun& r) { return r.result.interrupted; })
      .def_property_readonly("stopped_on_error", [](const PyRun& r) { return r.result.stopped_on_error; })
      .def_property_readonly("wall_seconds", [](const PyRun& r) { return r.result.wall_seconds; })
      .def_property_readonly(
          "reference",
          [](const PyRun& r) {
            py::dict d;
            d["length"] = r.result.reference.length;
            const Eigen::Vector3d& e = r.result.reference.first_frame_extent;
            d["first_frame_extent"] = py::make_tuple(e.x(), e.y(), e.z());
            d["up"] = axis_name(r.result.reference.up_axis);
            return d;
          },
          "The run's units, fixed by its first frame that read: the length unit (twice the largest "
          "vertex distance from the surface centroid), the first frame's bounding box, the up axis.")
      .def(
          "distances",
          [](py::object self, const std::string& name) {
            const PyRun& r = self.cast<const PyRun&>();
            r.require_dense("distances()");
            return matrix_view(r.result.distances[r.descriptor_index(name)], self);
          },
          py::arg("name"), "The N x N float32 distance matrix (read-only, shared with the result).")
      .def(
          "neighbors",
          [](py::object self, const std::string& name) {
            const PyRun& r = self.cast<const PyRun&>();
            if (r.config.neighbors == 0)
              throw OptionError("neighbors() needs a run with neighbors=K; this run has dense matrices: distances(name)");
            const NeighborLists& lists = r.result.neighbors[r.descriptor_index(name)];
            return py::make_tuple(matrix_view(lists.rows, self), matrix_view(lists.distances, self));
          },
          py::arg("name"),
          "With neighbors=K: (rows, distances), N x K int32 and float32, each row's K nearest rows, nearest "
          "first (-1 and NaN pad); read-only, shared with the result.")
      .def(
          "features",
          [](py::object self, const std::string& name) {
            const PyRun& r = self.cast<const PyRun&>();
            return matrix_view(r.result.features[r.descriptor_index(name)], self);
          },
          py::arg("name"), "The N x D float32 descriptor vectors (read-only, shared with the result).");
  m.def("ground_truth", &ground_truth, py::arg("frames"), py::arg("up") = "y", py::arg("threshold") = py::none(),
        py::arg("ratio") = default_similarity_ratio,
        "Ground truth of frames that share vertices (paths or (V, F) pairs), as `seqsim eval` computes it: "
        "{'hausdorff': N x N registered Hausdorff distances, 'truly_similar': N x N bool (below the threshold), "
        "'threshold', 'height'}. The threshold is ratio (10/170) times the first frame's height along up, "
        "unless given.");
  m.def(
      "roc",
      [](const py::handle& distances, const py::handle& truly_similar_pairs) {
        const Eigen::MatrixXd d = square_matrix(distances, "distances");
        const auto t = py::array_t<bool, py::array::forcecast>::ensure(truly_similar_pairs);
        if (!t || t.ndim() != 2 || t.shape(0) != d.rows() || t.shape(1) != d.cols())
          throw OptionError("truly_similar must be a boolean matrix of the distances' shape");
        SimilarityMask mask(d.rows(), d.cols());
        for (Eigen::Index i = 0; i < d.rows(); ++i)
          for (Eigen::Index j = 0; j < d.cols(); ++j) mask(i, j) = t.at(i, j);
        const LabelledPairs pairs = upper_triangle_pairs(d, mask);
        return roc_dict(roc_curve(pairs), pairs.missing);
      },
      py::arg("distances"), py::arg("truly_similar"),
      "ROC analysis of a distance matrix against ground truth (the upper triangle's pairs; NaN "
      "distances left out and counted): auc, average_precision, tpr_at_fpr_5/10, equal_error_rate, "
      "pairs, and the curve (fpr, tpr, threshold arrays).");
  m.def(
      "evaluate",
      [](const std::string& directory, const std::string& up, const py::object& threshold, bool write) {
        EvaluationOptions options;
        if (!up.empty()) options.up = parse_axis(up);
        if (!threshold.is_none()) options.threshold = threshold.cast<double>();
        options.pair_distances = feature_pair_distances(directory);  // a --neighbors run's sampled pairs
        RunEvaluation evaluation;
        {
          py::gil_scoped_release release;
          evaluation = evaluate_run(directory, options);
          if (write) write_evaluation_outputs(evaluation);
        }
        py::dict out;
        for (const DescriptorEvaluation& d : evaluation.descriptors) {
          out[py::str(d.name)] = d.curve && !d.groups.empty() ? roc_dict(*d.curve, d.groups.front().missing_pairs) : py::dict();
        }
        return out;
      },
      py::arg("directory"), py::arg("up") = "", py::arg("threshold") = py::none(), py::arg("write") = true,
      "`seqsim eval` on a finished run directory: per descriptor, the ROC numbers and curve over all "
      "pairs (an empty dict where they are undefined); with write, eval.json and roc/ as the CLI writes. "
      "A --neighbors run is evaluated on a uniform sample of 100,000 pairs (every pair when it has no "
      "more), as `seqsim eval` does; eval.json then holds the intervals and the lists' scores.");
  m.def(
      "transitions",
      [](const PyRun& run, const std::string& descriptors, double fps, double window, double min_gap, double threshold,
         double factor, int refine_frames) {
        const RunTransitions t = run_transitions(run, descriptors, fps, window, min_gap, threshold, factor, refine_frames);
        return transitions_list(t, layout_of(run.result));
      },
      py::arg("result"), py::arg("descriptors") = "auto", py::arg("fps") = 25.0, py::arg("window") = 1.0 / 3.0,
      py::arg("min_gap") = 1.0, py::arg("threshold") = 0.0, py::arg("factor") = 1.5, py::arg("refine_frames") = 0,
      "Motion-graph transitions of a Result, as the CLI's default search finds them (docs/transitions.md): "
      "a list of {from, to (each {row, clip, frame}), cost, blend_frames, in_graph}, with refine_frames > 0 also "
      "search_from, search_to (the windowed minimum it was refined from) and frame_cost. descriptors: 'auto' or "
      "'NAME:W,NAME:W'; the others are the CLI's --fps, --window, --min-gap, --transition-threshold, "
      "--transition-factor, --refine-frames.");
  m.def(
      "playlist",
      [](const PyRun& run, int walk, int start, int goal, std::uint64_t seed, const std::string& descriptors, double fps,
         double window, double min_gap, double threshold, double factor, double penalty, int refine_frames) {
        const RunTransitions t = run_transitions(run, descriptors, fps, window, min_gap, threshold, factor, refine_frames);
        const ClipLayout layout = layout_of(run.result);
        std::vector<PlaylistEntry> playlist;
        if (walk > 0) {
          if (walk > 10'000'000) throw OptionError("walk must be in [1, 10000000] frames");
          int first = start;
          for (int row = 0; first < 0 && row < layout.rows(); ++row)
            if (t.graph.kept[static_cast<std::size_t>(row)]) first = row;
          if (first < 0) throw Error("the motion graph is empty: no transitions form a loop");
          playlist = random_walk_playlist(t.graph, first, walk, seed);
          assign_blend_weights(playlist, t.graph, layout);
        } else {
          if (start < 0 || goal < 0) throw OptionError("give walk=FRAMES, or start and goal rows");
          playlist = shortest_playlist(t.graph, layout, t.search.playback, start, goal, penalty >= 0 ? penalty : t.search.threshold);
        }
        return playlist_list(playlist, layout);
      },
      py::arg("result"), py::arg("walk") = 0, py::arg("start") = -1, py::arg("goal") = -1, py::arg("seed") = 1,
      py::arg("descriptors") = "auto", py::arg("fps") = 25.0, py::arg("window") = 1.0 / 3.0, py::arg("min_gap") = 1.0,
      py::arg("threshold") = 0.0, py::arg("factor") = 1.5, py::arg("penalty") = -1.0, py::arg("refine_frames") = 0,
      "A playlist through the motion graph, as `seqsim path`: a random walk of `walk` frames from row `start` "
      "(default: the first row in the graph), or the cheapest path from row `start` to row `goal`. A list of "
      "{row, clip, frame, via_transition, blend_from_row, blend_weight}. The transition settings are those of "
      "transitions().");
  m.def("_run", &run_frames, py::arg("frames"), py::arg("clips"), py::arg("descriptors"), py::arg("parameters"),
        py::arg("metrics"), py::arg("threads"), py::arg("seed"), py::arg("up"), py::arg("on_error"), py::arg("output"),
        py::arg("transitions"), py::arg("neighbors") = 0, py::arg("neighbors_approximate") = 0,
        py::arg("fill_holes") = 0, py::arg("smooth") = 0, py::arg("progress") = py::none());
}
