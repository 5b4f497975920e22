#include "seqsim/descriptors/pose_oblivious_values.hpp"

#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/descriptors/cdf_histogram.hpp"
#include "seqsim/descriptors/cf_histogram.hpp"
#include "seqsim/descriptors/df_histogram.hpp"
#include "seqsim/descriptors/sampled_histogram.hpp"
#include "seqsim/io/npy.hpp"

namespace seqsim {
namespace {

// The per-frame intermediates, each a distinct type for FrameContext::product<T>.
template <bool refit>
struct FrameRayScene {
  std::shared_ptr<const RayScene> scene;
};
struct FrameVertexWeights {
  Eigen::VectorXd weights;
};

std::string key_of(const ShapeDiameterOptions& o) {
  char text[160];
  std::snprintf(text, sizeof text, "%.17g|%d|%.17g|%.17g|%d|%d|%.17g", o.cone_angle, o.rays, o.trim_low, o.trim_high,
                o.smoothing_passes, o.refit, o.normalization_quantile);
  return text;
}

std::string key_of(const CentricityOptions& o) {
  // Exact mode ignores the source count.
  return std::to_string(o.exact) + "|" + std::to_string(o.exact ? 0 : o.sources) + "|" + std::to_string(o.shortcut_edges);
}

}  // namespace

const RayScene& frame_ray_scene(const FrameContext& frame, bool refit) {
  if (refit)
    return *frame
                .product<FrameRayScene<true>>("", [&f = frame] {
                  return FrameRayScene<true>{RayScenePool::frames().acquire(f.mesh())};
                })
                .scene;
  return *frame
              .product<FrameRayScene<false>>("", [&f = frame] {
                return FrameRayScene<false>{std::make_shared<const RayScene>(f.mesh(), false)};
              })
              .scene;
}

const ShapeDiameterValues& frame_shape_diameter(const FrameContext& frame, const ShapeDiameterOptions& options) {
  return frame.product<ShapeDiameterValues>(key_of(options), [&] {
    return shape_diameter(frame.mesh(), frame_ray_scene(frame, options.refit), options,
                          derive_seed(frame.seed(), 0, hash_name("shape-diameter")));
  });
}

const CentricityValues& frame_centricity(const FrameContext& frame, const CentricityOptions& options) {
  return frame.product<CentricityValues>(key_of(options), [&] {
    return centricity(frame.mesh(), options, derive_seed(frame.seed(), 0, hash_name("centricity")));
  });
}

const Eigen::VectorXd& frame_vertex_weights(const FrameContext& frame) {
  return frame
      .product<FrameVertexWeights>("", [&f = frame] {
        const TriangleSoup& mesh = f.mesh();
        const Eigen::VectorXd& areas = f.face_areas();
        const double total = f.total_area();
        if (!(total > 0.0)) throw NumericalError("the surface has zero area");
        FrameVertexWeights w{Eigen::VectorXd::Zero(mesh.V.rows())};
        for (Eigen::Index t = 0; t < mesh.F.rows(); ++t)
          for (int k = 0; k < 3; ++k) w.weights[mesh.F(t, k)] += areas[t] / (3.0 * total);
        return w;
      })
      .weights;
}

Eigen::VectorXd weighted_unit_histogram(const Eigen::VectorXd& values, const Eigen::VectorXd& weights, int bins) {
  Eigen::VectorXd histogram = Eigen::VectorXd::Zero(bins);
  for (Eigen::Index i = 0; i < values.size(); ++i)
    if (weights[i] > 0.0) histogram[clamped_bin(values[i], 1.0, bins)] += weights[i];
  const double total = histogram.sum();
  if (!(total > 0.0)) throw NumericalError("histogram: the surface has zero area");
  return histogram / total;
}

void describe(ParameterList& list, ShapeDiameterOptions& o) {
  list.real("cone_angle", o.cone_angle, {0.0, 180.0, true, true}, "full cone opening angle in degrees (paper IV: 120)");
  list.integer("rays", o.rays, Range::between(1, 4096), "rays per cone (paper IV: 50)");
  list.real("trim_low", o.trim_low, {0.0, 1.0, false, true},
            "fraction of the shortest hits discarded (paper IV: bottom 10%; trim_low + trim_high < 1)");
  list.real("trim_high", o.trim_high, {0.0, 1.0, false, true}, "fraction of the longest hits discarded (paper IV: top 30%)");
  list.integer("smoothing_passes", o.smoothing_passes, Range::between(0, 1000), "passes of one-ring averaging (paper IV: one)");
  list.real("normalization_quantile", o.normalization_quantile, {0.0, 1.0, true, false},
            "values divided by this area-weighted quantile of the surface and clamped to 1 (paper: 1, the largest value; see docs)");
  list.boolean("refit", o.refit,
               "refit a pooled Embree scene of the same topology instead of a new BVH per frame (measured slower, see docs)");
}

void describe(ParameterList& list, CentricityOptions& o) {
  list.boolean("exact", o.exact, "true: all-pairs geodesics (exact, slow); false: a midpoint rule over compact cells of the surface");
  list.integer("sources", o.sources, Range::at_least(1), "cells of the midpoint rule when exact is false, one shortest-path source per connected piece of a cell (error measured in docs)");
  list.boolean("shortcut_edges", o.shortcut_edges, "short-cut edges across adjacent triangles (Hilaga et al. 2001)");
}

std::vector<std::string> per_vertex_field_names() { return {"df", "cf"}; }

std::function<void(const FrameContext&)> per_vertex_writer(const std::string& directory,
                                                           const std::vector<std::string>& fields,
                                                           const std::vector<std::shared_ptr<Descriptor>>& descriptors) {
  bool want_df = false, want_cf = false;
  for (const std::string& field : fields) {
    if (field == "df") want_df = true;
    else if (field == "cf") want_cf = true;
    else throw OptionError("--per-vertex: unknown field '" + field + "' (known: df, cf)");
  }
  if (!want_df && !want_cf) throw OptionError("--per-vertex: no field given (known: df, cf)");
  ShapeDiameterOptions df_options;
  CentricityOptions cf_options;
  bool df_found = false, cf_found = false;
  for (const auto& descriptor : descriptors) {
    if (const auto* d = dynamic_cast<const DFHistogram*>(descriptor.get()); d && !df_found) {
      df_options = d->params().diameter;
      df_found = true;
    }
    if (const auto* c = dynamic_cast<const CFHistogram*>(descriptor.get()); c && !cf_found) {
      cf_options = c->params().centricity;
      cf_found = true;
    }
    if (const auto* j = dynamic_cast<const CDFHistogram*>(descriptor.get())) {
      if (!df_found) df_options = j->params().diameter;
      if (!cf_found) cf_options = j->params().centricity;
      df_found = cf_found = true;
    }
  }
  auto made = std::make_shared<std::once_flag>();
  return [=](const FrameContext& frame) {
    std::call_once(*made, [&] {
      std::error_code error;
      std::filesystem::create_directories(directory, error);
      if (!std::filesystem::is_directory(directory))
        throw OutputError("cannot create the per-vertex directory " + directory + ": " + error.message());
    });
    const std::string stem = (std::filesystem::path(directory) / std::to_string(frame.frame_index())).string();
    if (want_df)
      write_npy(stem + "_df.npy", frame_shape_diameter(frame, df_options).normalized.cast<float>());
    if (want_cf)
      write_npy(stem + "_cf.npy", frame_centricity(frame, cf_options).normalized.cast<float>());
  };
}

}  // namespace seqsim
