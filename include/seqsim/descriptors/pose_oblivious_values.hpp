#pragma once
/// \file
/// The per-vertex functions of the pose-oblivious signature as per-frame intermediates: the ray
/// scene, the local diameter (DF) and centricity (CF) values and the vertex weights, each computed
/// at most once per frame (and per option set) however many descriptors ask; and the hook that
/// writes them per vertex (`seqsim --per-vertex df,cf`).
///
/// Gal, Shamir, Cohen-Or, "Pose-oblivious shape signature", IEEE TVCG 13(2), 2007, sections IV-V.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "seqsim/descriptors/descriptor.hpp"
#include "seqsim/geometry/centricity.hpp"
#include "seqsim/geometry/ray_scene.hpp"
#include "seqsim/geometry/shape_diameter.hpp"

namespace seqsim {

/// The frame's Embree scene, built once per frame for every descriptor that casts rays. With
/// \p refit it comes from RayScenePool::frames(): a frame with the topology of an earlier,
/// finished frame gets that frame's scene with its own vertices and a refitted BVH.
const RayScene& frame_ray_scene(const FrameContext& frame, bool refit = false);

/// The frame's DF for \p options (seeded from the frame's seed and the stream "shape-diameter").
const ShapeDiameterValues& frame_shape_diameter(const FrameContext& frame, const ShapeDiameterOptions& options);

/// The frame's CF for \p options (fast-mode sources from the frame's seed and the stream "centricity").
const CentricityValues& frame_centricity(const FrameContext& frame, const CentricityOptions& options);

/// #V vertex influence (section V): a third of the area of the vertex's triangles over the
/// total area, so that the weights sum to 1 and a histogram weighted by them measures area, not
/// vertex density.
const Eigen::VectorXd& frame_vertex_weights(const FrameContext& frame);

/// The normalised histogram of \p values in [0, 1] over \p bins equal bins (1 goes to the last),
/// each value counted with its weight. \pre same sizes, weights >= 0 with a positive sum.
Eigen::VectorXd weighted_unit_histogram(const Eigen::VectorXd& values, const Eigen::VectorXd& weights, int bins);

/// The declared fields of the DF and CF options, for the descriptors' describe().
void describe(ParameterList& list, ShapeDiameterOptions& options);
void describe(ParameterList& list, CentricityOptions& options);

/// Per-vertex fields a run can write.
std::vector<std::string> per_vertex_field_names();  // {"df", "cf"}

/// A function for RunConfig::frame_hook that writes, for every frame, `<directory>/<frame
/// index>_<field>.npy` (#V x 1 float32, the normalised DF or CF of each vertex in file order)
/// for each of \p fields. DF and CF use the options of the first selected descriptor that has
/// them (df or cdf; cf or cdf), else the defaults, so the values are the ones the run bins.
/// \throw OptionError for an unknown field.
std::function<void(const FrameContext&)> per_vertex_writer(const std::string& directory,
                                                           const std::vector<std::string>& fields,
                                                           const std::vector<std::shared_ptr<Descriptor>>& descriptors);

}  // namespace seqsim
