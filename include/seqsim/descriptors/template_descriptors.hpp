#pragma once
/// \file
/// Template-based descriptors ("A versatile framework for shape description", the template
/// paper, ../shared/papers, sections 4 to 9): per frame, normalise the mesh (9.2), compute a
/// feature function f on it (5), map f to the vertices of a template mesh T (6), divide by the
/// template's own feature function (9, implementation: g = f^ / f_T) and keep the first m
/// expansion coefficients of g in a basis on T (7), scaled so that the template's own descriptor
/// is (1, 0, ..., 0). Several templates: the descriptors are concatenated (paper Table 3).
///
/// Names TEMPLATE-MAPPING:
/// - TEMPLATE: `sphere` (built-in icosphere, 642 vertices), `frame` (the run's first frame,
///   decimated to template_vertices), `combined` (sphere and first frame, concatenated);
/// - MAPPING: `projection` (the ray from the origin; of several hits the one with the largest
///   feature value, the paper's rule: for the distance, the farthest, as Vranic and Saupe's
///   ray-based descriptor), `shepard` (alpha = 2), `mvc` (mean-value coordinates), `nearest`
///   (nearest surface point).
/// e.g. `template-sphere-mvc`. The `template` parameter, a list of mesh files and the words
/// `sphere` and `first-frame` separated by commas, replaces the name's template (so any name can
/// combine templates). The basis (Laplace-Beltrami eigenbasis, PCA from the frames given by
/// `pca_sample`, or diffusion wavelets) is a parameter. See docs/descriptors-template.md.
///
/// Each template's normalised mesh, own feature and basis are made once per run (per first frame
/// for `first-frame`) and shared by every frame.

#include <memory>
#include <string>
#include <vector>

#include "seqsim/descriptors/descriptor.hpp"
#include "seqsim/descriptors/family.hpp"
#include "seqsim/descriptors/template_basis.hpp"
#include "seqsim/descriptors/template_mapping.hpp"
#include "seqsim/geometry/frame_normalization.hpp"

namespace seqsim {

/// The basis the mapped function is expanded in (paper section 7).
enum class TemplateBasisKind {
  laplace_beltrami,   ///< `lbo`: Laplace-Beltrami eigenbasis of the template (7.1)
  pca,                ///< `pca`: PCA basis learned from the frames of pca_sample (7.3)
  diffusion_wavelets  ///< `wavelet`: diffusion wavelets (7.2)
};

struct TemplateDescriptorParameters {
  /// Templates: mesh files (.obj, .off, .ply), `sphere`, `first-frame`; empty = the name's own
  /// template. Several: descriptors concatenated (paper Table 3: best).
  std::vector<std::string> templates;
  /// Built-in sphere: icosphere subdivisions; 3 = 642 vertices, the nearest icosphere to the
  /// paper's ~500-vertex templates (section 9, implementation).
  int sphere_subdivisions = 3;
  /// Mesh and first-frame templates with more vertices are decimated to this many (quadric
  /// halfedge collapses; the paper simplifies its templates with QSlim to ~500 vertices); 0 = as given.
  int template_vertices = 500;
  /// m, coefficients kept per template (paper 9.2: m = 20).
  int coefficients = 20;
  /// Feature function: the distance to the centre of mass (paper's experiments), mean or
  /// Gaussian curvature, a normal component (these vanish on parts of any closed template: use
  /// divide=false), shape diameter (DF) or centricity (CF): the normalised per-vertex values of
  /// the pose-oblivious family with its default options, the frame's shared with df/cf/cdf, the
  /// template's own computed on the template mesh.
  TemplateFeature feature = TemplateFeature::DistanceToCentre;
  /// Projection: of several hits on a ray, the largest feature value (the paper) or the farthest.
  ProjectionHit projection_hit = ProjectionHit::largest;
  /// Shepard exponent alpha (paper Table 1: 1, 2, 3; 2 matches the mean-value far field).
  double shepard_alpha = 2.0;
  /// Shepard: area-uniform samples of the frame (paper: not given).
  int shepard_samples = 10000;
  TemplateBasisKind basis = TemplateBasisKind::laplace_beltrami;
  /// PCA sample: directories of frames or mesh files; pca_frames of their frames, evenly spaced,
  /// are normalised and mapped to learn the basis (the paper: its whole database).
  std::vector<std::string> pca_sample;
  int pca_frames = 40;
  /// Eigenbasis weight e^(-t lambda_i) on the squared differences (paper section 8), applied as
  /// e^(-t lambda_i / 2) on the coefficients so that the L2 distance is the weighted one; 0 = plain
  /// Euclidean (paper 9.2). lambda in units of the normalised template (unit sphere: l (l + 1)).
  double heat_time = 0.0;
  /// Diffusion wavelets: weight e^(t l_i) by level l_i (paper section 8; t > 0 stresses the
  /// coarse levels), applied as e^(t l_i / 2) on the coefficients; 0 = plain Euclidean.
  double level_weight = 0.0;
  /// Normalisation steps (paper 9.2); the same is applied to frames and templates.
  bool centre = true;
  bool scale = true;
  bool rotate = true;
  /// true: g = f^ / f_T (paper section 9, implementation); false: g = f^ (for features that
  /// vanish on the template, e.g. curvature on a flat part).
  bool divide = true;
};
void describe(ParameterList& list, TemplateDescriptorParameters& params);
/// Also reads every template file once. \throw OptionError (bad value), InputError (a template
/// file that cannot be read, naming it).
void validate(const TemplateDescriptorParameters& params);

/// One prepared template: the normalised (and decimated) mesh, its own feature and its basis.
struct PreparedTemplate {
  std::string label;  ///< the file name, `sphere` or `first-frame`
  TriangleSoup mesh;
  Eigen::VectorXd own_feature;  ///< f_T at the template's vertices
  TemplateBasis basis;
};

class TemplateDescriptor final : public DescriptorWithParameters<TemplateDescriptorParameters> {
 public:
  enum class Source { Sphere, FirstFrame, Combined };
  TemplateDescriptor(Source source, TemplateMapping mapping, TemplateDescriptorParameters params = {});
  ~TemplateDescriptor() override;

  std::string_view name() const override { return name_; }
  std::string_view summary() const override;
  std::string_view citation() const override;
  Metric default_metric() const override { return Metric::L2; }
  Invariance invariance() const override { return Invariance::similarity(); }
  /// \return m coefficients per template, concatenated. \throw NumericalError (a degenerate
  /// frame or template), InputError (a template file that cannot be read), OptionError (PCA
  /// basis without pca_sample).
  Eigen::VectorXd compute(const FrameContext& frame) const override;

  /// The templates as this frame's run uses them (made once per run, a RunContext product).
  std::shared_ptr<const std::vector<PreparedTemplate>> templates(const FrameContext& frame) const;
  /// The mapped g = f^ / f_T of \p frame on each template (before the expansion).
  std::vector<Eigen::VectorXd> mapped_functions(const FrameContext& frame) const;

 private:
  Source source_;
  TemplateMapping mapping_;
  std::string name_;
};

/// All names of the family, in registry order.
std::vector<std::string> template_descriptor_names();
/// A descriptor of the family by name. \throw OptionError for another name.
std::unique_ptr<Descriptor> make_template_descriptor(const std::string& name);

/// The family, with its --template option (see family.hpp).
const DescriptorFamily& template_family();

}  // namespace seqsim
