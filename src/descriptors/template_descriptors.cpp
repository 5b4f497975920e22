#include "seqsim/descriptors/template_descriptors.hpp"

#include <tbb/collaborative_call_once.h>

#include <cmath>
#include <exception>
#include <map>
#include <mutex>
#include <sstream>
#include <utility>

#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/descriptors/pose_oblivious_values.hpp"
#include "seqsim/geometry/decimation.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "seqsim/io/frame_list.hpp"
#include "seqsim/io/mesh_reader.hpp"

namespace seqsim {
namespace {

constexpr const char* sphere_word = "sphere";
constexpr const char* first_frame_word = "first-frame";

NormalizationOptions normalization_options(const TemplateDescriptorParameters& p) {
  NormalizationOptions options;
  options.centre = p.centre;
  options.scale = p.scale;
  options.rotate = p.rotate;
  return options;
}

TriangleSoup normalized_mesh(const TriangleSoup& mesh, const TemplateDescriptorParameters& p) {
  return normalized(mesh, frame_normalization(mesh, normalization_options(p)));
}

/// The normalised frame and its feature function, shared by the family's descriptors of a frame
/// (keyed by the settings they depend on).
struct NormalizedFrame {
  TriangleSoup mesh;
  FeatureFunction feature;
};

/// The frame normalised for the template family, with its feature function: a per-frame
/// product keyed by the settings it depends on, shared by the family's descriptors.
const NormalizedFrame& normalized_frame(const FrameContext& frame, const TemplateDescriptorParameters& p) {
  const std::string key = std::to_string(p.centre) + std::to_string(p.scale) + std::to_string(p.rotate) + ":" +
                          std::to_string(static_cast<int>(p.feature));
  return frame.product<NormalizedFrame>(key, [&] {
    NormalizedFrame made;
    made.mesh = normalized_mesh(frame.mesh(), p);
    const TemplateFeature kind = p.feature;
    if (kind == TemplateFeature::ShapeDiameter || kind == TemplateFeature::Centricity) {
      // DF and CF come from the per-frame shared values (pose_oblivious_values.hpp), so a run that
      // also computes df, cf or cdf with the default options casts its rays and runs its Dijkstra
      // sources once. They are computed on the original frame, not on the normalised one: the
      // normalisation is a translation, a rotation and a uniform scale, and the normalised DF
      // (ray lengths / their maximum, as the template paper has it; the df descriptor's own scale
      // is a quantile, but the rays are shared) and CF (mean geodesic distance / its maximum) are invariant
      // to rigid motion and uniform scale; normalised() keeps the vertex order, so the values
      // are the normalised mesh's vertex values.
      made.feature.kind = kind;
      made.feature.at_vertices = kind == TemplateFeature::ShapeDiameter
                                     ? by_largest(frame_shape_diameter(frame, ShapeDiameterOptions{}))
                                     : frame_centricity(frame, CentricityOptions{}).normalized;
    } else {
      made.feature = feature_function(made.mesh, kind);
    }
    return made;
  });
}

/// A frame's g on one template: a per-frame product, shared by the descriptors that map to the
/// same template with the same settings (template-combined-X and template-sphere-X of one run).
struct MappedFunction {
  Eigen::VectorXd g;
};

MappingOptions mapping_options(TemplateMapping mapping, const TemplateDescriptorParameters& p, std::uint64_t seed) {
  MappingOptions options;
  options.mapping = mapping;
  options.projection_hit = p.projection_hit;
  options.shepard_alpha = p.shepard_alpha;
  options.shepard_samples = p.shepard_samples;
  options.seed = seed;
  return options;
}

/// g = f^ / f_T (or f^) on one template.
Eigen::VectorXd mapped_function(const NormalizedFrame& model, const PreparedTemplate& t, TemplateMapping mapping,
                                const TemplateDescriptorParameters& p, std::uint64_t seed) {
  Eigen::VectorXd g = map_feature(model.mesh, model.feature, t.mesh.V, mapping_options(mapping, p, seed));
  if (p.divide) g = g.cwiseQuotient(t.own_feature);
  return g;
}

/// The seed of a template's own DF and CF values (feature_function): the seed of a frame whose
/// DF and CF are drawn with the same rays and sources.
constexpr std::uint64_t template_feature_seed = 0;

std::uint64_t shepard_seed(std::uint64_t frame_seed) {
  return derive_seed(frame_seed, 0, hash_name("template-shepard-samples"));
}

/// A template mesh, normalised as frames are, then decimated (collapses keep vertex positions, so
/// a first-frame template's vertices are vertices of the normalised first frame).
PreparedTemplate template_shape(const std::string& item, const TemplateDescriptorParameters& p,
                                const TriangleSoup* first_frame) {
  PreparedTemplate t;
  t.label = item;
  if (item == sphere_word) {
    // Normalised like a frame (its scale moves by the tessellation's 0.3%; its degenerate
    // principal axes give some fixed rotation), so that the icosphere as a frame is mapped onto
    // itself exactly: its own descriptor is (1, 0, ..., 0) for every mapping.
    t.mesh = normalized_mesh(icosphere(p.sphere_subdivisions, 1.0), p);
  } else {
    TriangleSoup mesh;
    if (item == first_frame_word) {
      if (!first_frame) throw NumericalError("template first-frame: the run has no first frame");
      mesh = *first_frame;
    } else {
      mesh = read_mesh(item).mesh;
    }
    mesh = normalized_mesh(mesh, p);
    t.mesh = p.template_vertices > 0 ? decimated(mesh, p.template_vertices) : std::move(mesh);
  }
  // DF and CF of the template are computed on the template mesh itself (as normalised and
  // decimated), with the rays and sources a frame of seed template_feature_seed would get.
  t.own_feature = feature_function(t.mesh, p.feature, template_feature_seed).at_vertices;
  if (p.divide) {
    const double largest = t.own_feature.cwiseAbs().maxCoeff();
    if (!(t.own_feature.cwiseAbs().minCoeff() > 1e-6 * largest))
      throw NumericalError("template " + item +
                           ": its own feature function vanishes at a vertex, so g = f / f_T is undefined "
                           "(set divide=false, or use another template or feature)");
  }
  return t;
}

/// The frames a PCA basis is learned from: pca_frames of pca_sample's, evenly spaced.
std::vector<std::string> pca_sample_paths(const TemplateDescriptorParameters& p) {
  if (p.pca_sample.empty())
    throw OptionError("basis=pca needs pca_sample: directories of frames or mesh files, separated by commas");
  const std::vector<std::string> all = collect_frame_paths(p.pca_sample, false);
  std::vector<std::string> chosen;
  const std::size_t count = std::min<std::size_t>(all.size(), static_cast<std::size_t>(p.pca_frames));
  for (std::size_t k = 0; k < count; ++k) chosen.push_back(all[k * all.size() / count]);
  return chosen;
}

std::vector<PreparedTemplate> prepare_templates(const std::vector<std::string>& items, TemplateMapping mapping,
                                                const TemplateDescriptorParameters& p, const TriangleSoup* first_frame) {
  std::vector<PreparedTemplate> templates;
  for (const std::string& item : items) templates.push_back(template_shape(item, p, first_frame));
  if (p.basis == TemplateBasisKind::laplace_beltrami) {
    for (PreparedTemplate& t : templates) t.basis = laplace_beltrami_basis(t.mesh, p.coefficients);
    return templates;
  }
  if (p.basis == TemplateBasisKind::diffusion_wavelets) {
    for (PreparedTemplate& t : templates) t.basis = diffusion_wavelet_basis(t.mesh, p.coefficients);
    return templates;
  }
  std::vector<std::vector<Eigen::VectorXd>> samples(templates.size());
  const std::vector<std::string> paths = pca_sample_paths(p);
  for (std::size_t k = 0; k < paths.size(); ++k) {
    NormalizedFrame model;
    model.mesh = normalized_mesh(read_mesh(paths[k]).mesh, p);
    model.feature = feature_function(model.mesh, p.feature, derive_seed(1, k, 0));
    for (std::size_t i = 0; i < templates.size(); ++i)
      samples[i].push_back(mapped_function(model, templates[i], mapping, p, shepard_seed(derive_seed(1, k, 0))));
  }
  for (std::size_t i = 0; i < templates.size(); ++i)
    templates[i].basis = pca_basis(templates[i].mesh, samples[i], p.coefficients);
  return templates;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Parameters

void describe(ParameterList& list, TemplateDescriptorParameters& p) {
  list.list("template", p.templates,
            "templates separated by commas: mesh files, 'sphere', 'first-frame' (empty: the name's own); several "
            "are concatenated (paper Table 3)");
  list.integer("sphere_subdivisions", p.sphere_subdivisions, Range::between(0, 6),
               "built-in sphere: icosphere subdivisions (3 = 642 vertices, near the paper's ~500-vertex templates)");
  list.integer("template_vertices", p.template_vertices, Range::at_least(4).with_zero(),
               "mesh and first-frame templates are decimated to this many vertices (paper: QSlim, ~500); 0 = as given");
  list.integer("coefficients", p.coefficients, Range::between(1, 1000), "m, coefficients per template (paper 9.2: 20)");
  list.choice("feature", p.feature,
              {{"distance", TemplateFeature::DistanceToCentre},
               {"mean-curvature", TemplateFeature::MeanCurvature},
               {"gaussian-curvature", TemplateFeature::GaussianCurvature},
               {"normal-x", TemplateFeature::NormalX},
               {"normal-y", TemplateFeature::NormalY},
               {"normal-z", TemplateFeature::NormalZ},
               {"shape-diameter", TemplateFeature::ShapeDiameter},
               {"centricity", TemplateFeature::Centricity}},
              "the function mapped: distance to the centre of mass (paper 9.2), mean or Gaussian curvature, a normal "
              "component (with divide=false), shape diameter (DF) or centricity (CF) (normalised, as df/cf with "
              "their defaults)");
  list.choice("projection_hit", p.projection_hit,
              {{"largest", ProjectionHit::largest}, {"farthest", ProjectionHit::farthest}},
              "projection mapping, several hits on a ray: the largest feature value (the paper's rule, section 2) or "
              "the farthest hit (measured better for some features, docs); the same for feature=distance");
  list.real("shepard_alpha", p.shepard_alpha, Range::positive(16), "Shepard exponent alpha (paper Table 1: 1, 2, 3)");
  list.integer("shepard_samples", p.shepard_samples, Range::between(1, 10'000'000),
               "Shepard: area-uniform samples of the frame");
  list.choice("basis", p.basis,
              {{"lbo", TemplateBasisKind::laplace_beltrami},
               {"pca", TemplateBasisKind::pca},
               {"wavelet", TemplateBasisKind::diffusion_wavelets}},
              "lbo = Laplace-Beltrami eigenbasis (paper 7.1), pca = PCA basis learned from pca_sample (7.3), "
              "wavelet = diffusion wavelets (7.2)");
  list.list("pca_sample", p.pca_sample, "PCA: directories of frames or mesh files, separated by commas");
  list.integer("pca_frames", p.pca_frames, Range::between(1, 100'000), "PCA: frames of pca_sample used, evenly spaced");
  list.real("heat_time", p.heat_time, Range::at_least(0),
            "eigenbasis: t of the weighted distance sum e^(-t lambda_i) (c_i - c'_i)^2 (paper 8); 0 = L2");
  list.real("level_weight", p.level_weight, Range::between(-50, 50),
            "diffusion wavelets: t of the weighted distance sum e^(t l_i) (c_i - c'_i)^2, l_i the level (paper 8); 0 = L2");
  list.boolean("centre", p.centre, "normalisation: centre of mass to the origin (paper 9.2)");
  list.boolean("scale", p.scale, "normalisation: scale to unit variance (paper 9.2)");
  list.boolean("rotate", p.rotate, "normalisation: area-weighted PCA rotation (paper 9.2)");
  list.boolean("divide", p.divide, "true: g = mapped f / template's own f (paper 9); false: g = mapped f");
}

void validate(const TemplateDescriptorParameters& p) {
  for (const std::string& item : p.templates) {
    if (item == sphere_word || item == first_frame_word) continue;
    if (!is_mesh_file_name(item))
      throw OptionError("template file " + item + ": not a mesh file name (.obj, .off, .ply), nor 'sphere' or 'first-frame'");
    const LoadedMesh loaded = read_mesh(item);  // \throw InputError naming the file
    if (loaded.mesh.F.rows() == 0) throw InputError(item, 0, "the template has no faces");
  }
}

// ---------------------------------------------------------------------------------------------
// The descriptor

TemplateDescriptor::TemplateDescriptor(Source source, TemplateMapping mapping, TemplateDescriptorParameters params)
    : DescriptorWithParameters(std::move(params), Metric::L2),
      source_(source),
      mapping_(mapping) {
  const char* source_name = source == Source::Sphere ? "sphere" : source == Source::FirstFrame ? "frame" : "combined";
  name_ = std::string("template-") + source_name + "-" + mapping_name(mapping);
}

TemplateDescriptor::~TemplateDescriptor() = default;

std::string_view TemplateDescriptor::summary() const {
  switch (source_) {
    case Source::Sphere: return "distance to the centre mapped to a sphere template, first m Laplace-Beltrami coefficients";
    case Source::FirstFrame:
      return "distance to the centre mapped to the run's first frame (decimated), first m Laplace-Beltrami coefficients";
    case Source::Combined:
      return "distance to the centre mapped to the sphere and the run's first frame (or -p NAME.template=FILE:...), "
             "coefficients concatenated";
  }
  return "";
}

std::string_view TemplateDescriptor::citation() const {
  return "Rustamov, A versatile framework for shape description (the template paper), sections 4-9";
}

std::shared_ptr<const std::vector<PreparedTemplate>> TemplateDescriptor::templates(const FrameContext& frame) const {
  std::vector<std::string> items;
  if (!params_.templates.empty()) {
    items = params_.templates;
  } else if (source_ == Source::Sphere) {
    items = {sphere_word};
  } else if (source_ == Source::FirstFrame) {
    items = {first_frame_word};
  } else {
    items = {sphere_word, first_frame_word};
  }
  // Everything the prepared templates depend on: this descriptor (its mapping) and its settings.
  std::string key = "templates:" + name_, settings;
  for (const ParameterValue& value : parameters()) {
    key += ";" + value.name + "=" + value.value;
    if (value.name != "template") settings += ";" + value.name + "=" + value.value;
  }
  using Prepared = std::shared_ptr<const std::vector<PreparedTemplate>>;
  const TriangleSoup* first_frame = &frame.run().first_frame().mesh();
  return frame.run().product<Prepared>(key, [&] {
    if (params_.basis == TemplateBasisKind::pca)  // learned from mapped functions: this mapping's own
      return std::make_shared<const std::vector<PreparedTemplate>>(prepare_templates(items, mapping_, params_, first_frame));
    // An eigen or wavelet basis does not depend on the mapping: each template is prepared once for
    // the run (decimation, own feature, basis), shared by the four mappings and the combined
    // descriptors (one first-frame preparation instead of eight).
    std::vector<PreparedTemplate> prepared;
    for (const std::string& item : items)
      prepared.push_back(frame.run().product<PreparedTemplate>("template:" + item + settings, [&] {
        return prepare_templates({item}, mapping_, params_, first_frame).front();
      }));
    return std::make_shared<const std::vector<PreparedTemplate>>(std::move(prepared));
  });
}

std::vector<Eigen::VectorXd> TemplateDescriptor::mapped_functions(const FrameContext& frame) const {
  const auto prepared = templates(frame);
  const NormalizedFrame& model = normalized_frame(frame, params_);
  // Everything g depends on but the basis: template, mapping, template and mapping settings.
  std::string settings = mapping_name(mapping_);
  for (const ParameterValue& value : parameters())
    if (value.name != "template" && value.name != "coefficients" && value.name != "basis" &&
        value.name != "pca_sample" && value.name != "pca_frames" && value.name != "heat_time" &&
        value.name != "level_weight")
      settings += ";" + value.name + "=" + value.value;
  std::vector<Eigen::VectorXd> out;
  for (const PreparedTemplate& t : *prepared)
    out.push_back(frame
                      .product<MappedFunction>(t.label + "|" + settings,
                                               [&] {
                                                 return MappedFunction{mapped_function(model, t, mapping_, params_,
                                                                                       shepard_seed(frame.seed()))};
                                               })
                      .g);
  return out;
}

Eigen::VectorXd TemplateDescriptor::compute(const FrameContext& frame) const {
  const auto prepared = templates(frame);
  const std::vector<Eigen::VectorXd> g = mapped_functions(frame);
  std::vector<Eigen::VectorXd> parts;
  Eigen::Index size = 0;
  for (std::size_t i = 0; i < prepared->size(); ++i) {
    const TemplateBasis& basis = (*prepared)[i].basis;
    Eigen::VectorXd c = expansion_coefficients(basis, g[i]);
    if (params_.basis == TemplateBasisKind::laplace_beltrami && params_.heat_time > 0.0)
      c = c.cwiseProduct((-0.5 * params_.heat_time * basis.values.array()).exp().matrix());
    if (params_.basis == TemplateBasisKind::diffusion_wavelets && params_.level_weight != 0.0)
      c = c.cwiseProduct((0.5 * params_.level_weight * basis.values.array()).exp().matrix());
    size += c.size();
    parts.push_back(std::move(c));
  }
  Eigen::VectorXd out(size);
  Eigen::Index at = 0;
  for (const Eigen::VectorXd& c : parts) {
    out.segment(at, c.size()) = c;
    at += c.size();
  }
  if (!out.allFinite()) throw NumericalError(name_ + ": non-finite coefficients");
  return out;
}

std::vector<std::string> template_descriptor_names() {
  std::vector<std::string> names;
  for (const char* source : {"sphere", "frame", "combined"})
    for (const char* mapping : {"projection", "shepard", "mvc", "nearest"})
      names.push_back(std::string("template-") + source + "-" + mapping);
  return names;
}

std::unique_ptr<Descriptor> make_template_descriptor(const std::string& name) {
  const std::string prefix = "template-";
  for (auto source : {TemplateDescriptor::Source::Sphere, TemplateDescriptor::Source::FirstFrame,
                      TemplateDescriptor::Source::Combined})
    for (auto mapping :
         {TemplateMapping::Projection, TemplateMapping::Shepard, TemplateMapping::MeanValue, TemplateMapping::Nearest}) {
      auto descriptor = std::make_unique<TemplateDescriptor>(source, mapping);
      if (descriptor->name() == name) return descriptor;
    }
  throw OptionError("unknown template descriptor '" + name + "'");
}

namespace {

/// The template family: 12 descriptors, and --template FILES, the template list (mesh files,
/// 'sphere', 'first-frame'; comma-separated, repeatable, concatenated in order) of every
/// selected template-* descriptor, whose name then gives only the mapping. Applied before
/// --param, so NAME.template=... still sets one descriptor's own.
class TemplateFamily : public DescriptorFamily {
 public:
  std::string_view name() const override { return "template"; }
  std::vector<std::string> descriptor_names() const override { return template_descriptor_names(); }
  std::unique_ptr<Descriptor> make(const std::string& name) const override { return make_template_descriptor(name); }
  std::vector<FamilyOption> options() const override {
    return {{"template", "FILES",
             "mesh files (comma-separated, repeatable; also 'sphere', 'first-frame'): the templates of every "
             "template-* descriptor, concatenated in the order given (the name then gives only the mapping)",
             true}};
  }
  bool configure(const FamilyOption&, const std::vector<std::string>& values,
                 const std::vector<std::shared_ptr<Descriptor>>& selected, const FamilySetup&) const override {
    const std::string joined = join_commas(option_list_items("template", values));
    // Checks each item is a mesh file name or a built-in.
    for (const auto& d : selected) d->set_parameter("template", joined);
    return !selected.empty();
  }
};

}  // namespace

const DescriptorFamily& template_family() {
  static const TemplateFamily family;
  return family;
}

}  // namespace seqsim
