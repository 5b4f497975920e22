// Template family, descriptors: bases, the template's own descriptor, the paper's 9.1
// reproduction (ray-based descriptor), rigid-motion invariance, run-level sharing, errors.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "descriptor_checks.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/core/random.hpp"
#include "seqsim/descriptors/registry.hpp"
#include "seqsim/descriptors/template_basis.hpp"
#include "seqsim/descriptors/template_descriptors.hpp"
#include "seqsim/geometry/frame_normalization.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "template_test_shapes.hpp"
#include "test_support.hpp"

using namespace seqsim;
using Catch::Matchers::Contains;

namespace {

TemplateDescriptor sphere_descriptor(TemplateMapping mapping) {
  return TemplateDescriptor(TemplateDescriptor::Source::Sphere, mapping);
}

Eigen::VectorXd unit_vector(Eigen::Index size) {
  Eigen::VectorXd e = Eigen::VectorXd::Zero(size);
  e[0] = 1.0;
  return e;
}

Eigen::VectorXd in_run(const Descriptor& d, const TriangleSoup& mesh, const TriangleSoup& first) {
  const auto reference = RunContext::from_first_frame(first);
  return d.compute(FrameContext(mesh, 0, 7, reference));
}

}  // namespace

TEST_CASE("template Laplace-Beltrami basis is orthonormal in the mass inner product, sphere spectrum l(l+1)") {
  const TriangleSoup sphere = icosphere(3);
  const TemplateBasis basis = laplace_beltrami_basis(sphere, 20);
  REQUIRE(basis.vectors.cols() == 20);
  const Eigen::MatrixXd gram = basis.vectors.transpose() * basis.B.asDiagonal() * basis.vectors;
  CHECK((gram - Eigen::MatrixXd::Identity(20, 20)).cwiseAbs().maxCoeff() < 1e-8);
  CHECK(std::abs(basis.values[0]) < 1e-8);
  for (int i = 1; i <= 3; ++i) CHECK(basis.values[i] == Approx(2.0).epsilon(0.02));   // l = 1
  for (int i = 4; i <= 8; ++i) CHECK(basis.values[i] == Approx(6.0).epsilon(0.03));   // l = 2
  CHECK(basis.unit == Approx(std::sqrt(basis.B.sum())).epsilon(1e-10));
  CHECK(basis.B.sum() == Approx(4.0 * M_PI).epsilon(0.01));
}

TEST_CASE("template PCA basis is orthonormal and its reconstruction error decreases with m") {
  const TriangleSoup sphere = icosphere(2);
  Rng rng(3);
  std::vector<Eigen::VectorXd> functions;
  for (int k = 0; k < 12; ++k) {
    Eigen::VectorXd f(sphere.V.rows());
    const double a = rng.uniform(), b = rng.uniform(), c = rng.uniform();
    for (Eigen::Index i = 0; i < f.size(); ++i)
      f[i] = 1.0 + a * sphere.V(i, 0) + b * sphere.V(i, 1) * sphere.V(i, 2) + c * std::sin(4.0 * sphere.V(i, 2)) +
             0.05 * rng.uniform();
    functions.push_back(f);
  }
  const TemplateBasis basis = pca_basis(sphere, functions, 20);
  REQUIRE(basis.vectors.cols() == 11);  // 12 centred functions span at most 11 dimensions
  const Eigen::MatrixXd gram = basis.vectors.transpose() * basis.B.asDiagonal() * basis.vectors;
  CHECK((gram - Eigen::MatrixXd::Identity(11, 11)).cwiseAbs().maxCoeff() < 1e-10);
  for (Eigen::Index i = 1; i < basis.values.size(); ++i) CHECK(basis.values[i] <= basis.values[i - 1]);
  double previous = std::numeric_limits<double>::infinity();
  for (int m = 0; m <= 11; ++m) {
    double error = 0.0;
    for (const Eigen::VectorXd& f : functions) {
      const Eigen::VectorXd u = f - basis.mean;
      Eigen::VectorXd r = u;
      for (int i = 0; i < m; ++i) r -= basis.vectors.col(i) * basis.vectors.col(i).dot(basis.B.cwiseProduct(u));
      error += r.dot(basis.B.cwiseProduct(r));
    }
    INFO("m " << m << " error " << error);
    if (m > 0) CHECK(error < previous);
    if (m == 3) CHECK(error < 0.2 * previous + 1e-300);  // three main directions carry most of it
    previous = error;
  }
  CHECK(previous < 1e-18 * functions.size() + 1e-12);
}

TEST_CASE("template's own descriptor is (1, 0, ..., 0)") {
  // Paper section 9, implementation: S = T gives g = 1 and desc_T(T) = (a, 0, ..., 0), a scaled to 1.
  const TriangleSoup sphere = icosphere(3);
  for (const TemplateMapping mapping : {TemplateMapping::Projection, TemplateMapping::MeanValue}) {
    INFO(mapping_name(mapping));
    const Eigen::VectorXd c = test::describe_frame(sphere_descriptor(mapping), sphere);
    REQUIRE(c.size() == 20);
    CHECK((c - unit_vector(20)).cwiseAbs().maxCoeff() < 2e-5);  // float rays for projection
  }
  // Shepard interpolates samples inside the faces (radius < 1): close, not exact.
  const Eigen::VectorXd shepard = test::describe_frame(sphere_descriptor(TemplateMapping::Shepard), sphere);
  CHECK(shepard[0] == Approx(1.0).epsilon(0.01));
  CHECK(shepard.tail(19).cwiseAbs().maxCoeff() < 0.01);
  // The run's first frame as the template: mean-value interpolation at its own (kept) vertices.
  for (const auto& [name, mesh] : test::asymmetric_template_shapes()) {
    INFO(name);
    const TemplateDescriptor frame_mvc(TemplateDescriptor::Source::FirstFrame, TemplateMapping::MeanValue);
    const Eigen::VectorXd own = test::describe_frame(frame_mvc, mesh);
    CHECK((own - unit_vector(20)).cwiseAbs().maxCoeff() < 1e-8);
    // A moved copy of the first frame is the same shape: also (1, 0, ..., 0).
    const TriangleSoup moved = transformed(mesh, test::some_rotation(2.0), Eigen::Vector3d(1.0, 0.0, -3.0), 0.5);
    CHECK((in_run(frame_mvc, moved, mesh) - unit_vector(20)).cwiseAbs().maxCoeff() < 1e-6);
    // Another shape is not.
    CHECK((in_run(frame_mvc, test::template_blob(), mesh) - unit_vector(20)).norm() > (name == "blob" ? -1.0 : 0.05));
  }
}

TEST_CASE("template paper 9.1: distance, sphere, projection equals the ray-based extent function expanded directly") {
  // Vranic and Saupe's ray-based descriptor: r(u) = the largest distance from the centre of mass
  // at which the ray in direction u meets the (normalised) surface. For a box of half-sides h in
  // its principal frame, r(u) = min_i h_i / |u_i|, in closed form.
  const Eigen::Vector3d sides(2.0, 1.4, 0.8);
  const TriangleSoup mesh = transformed(box(sides, 6), test::some_rotation(0.9), Eigen::Vector3d(0.4, -1.0, 2.0));
  const double scale = frame_normalization(mesh).scale;
  const Eigen::Vector3d h = 0.5 * scale * sides;  // axes in decreasing variance: x, y, z
  const TemplateDescriptor projection = sphere_descriptor(TemplateMapping::Projection);
  const FrameContext frame(mesh, 0, 7, RunContext::from_first_frame(mesh));
  const PreparedTemplate& sphere_template = (*projection.templates(frame))[0];
  const TriangleSoup& sphere = sphere_template.mesh;  // the normalised icosphere
  Eigen::VectorXd extent(sphere.V.rows());
  for (Eigen::Index i = 0; i < sphere.V.rows(); ++i) {
    const Eigen::Vector3d u = sphere.V.row(i).transpose().normalized();
    double r = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k)
      if (std::abs(u[k]) > 0.0) r = std::min(r, h[k] / std::abs(u[k]));
    extent[i] = r / sphere.V.row(i).norm();  // g = f^ / f_T, f_T = |t|
  }
  const Eigen::VectorXd direct = expansion_coefficients(sphere_template.basis, extent);
  const Eigen::VectorXd framework = projection.compute(frame);
  INFO("direct " << direct.transpose() << "\nframework " << framework.transpose());
  CHECK((framework - direct).cwiseAbs().maxCoeff() < 1e-5);
  CHECK(direct.tail(19).norm() > 0.1);  // a box is far from a sphere: the check is not vacuous
  // The mapped function itself: the extent at every direction.
  const std::vector<Eigen::VectorXd> g = projection.mapped_functions(frame);
  CHECK((g[0] - extent).cwiseAbs().maxCoeff() < 1e-5);
}

TEST_CASE("template projection takes the farthest hit and 0 where the ray misses") {
  // A torus about z: a ray in the equatorial plane meets it at R - r and R + r (the farthest is
  // kept); the axis misses it.
  const TriangleSoup t = torus(2.0, 0.5, 192, 96);
  Vertices points(3, 3);
  points << 1.0, 0.0, 0.0, 0.0, -3.0, 0.0, 0.0, 0.0, 1.0;
  MappingOptions options;
  options.mapping = TemplateMapping::Projection;
  const Eigen::VectorXd mapped = map_feature(t, feature_function(t, TemplateFeature::DistanceToCentre), points, options);
  CHECK(mapped[0] == Approx(2.5).epsilon(1e-5));
  CHECK(mapped[1] == Approx(2.5).epsilon(1e-3));  // between tessellation vertices
  CHECK(mapped[2] == 0.0);
}

TEST_CASE("template descriptors are invariant to rigid motion and scale after normalisation") {
  for (const TemplateMapping mapping : {TemplateMapping::Projection, TemplateMapping::Shepard, TemplateMapping::MeanValue}) {
    TemplateDescriptorParameters params;
    params.shepard_samples = 3000;
    const TemplateDescriptor d(TemplateDescriptor::Source::Sphere, mapping, params);
    std::vector<Eigen::VectorXd> of_shapes;
    for (const auto& [name, mesh] : test::asymmetric_template_shapes()) {
      INFO(mapping_name(mapping) << " " << name);
      const Eigen::VectorXd a = test::describe_frame(d, mesh);
      for (const double angle : {0.5, 2.5}) {
        const TriangleSoup moved = transformed(mesh, test::some_rotation(angle), Eigen::Vector3d(2.0, -1.0, 0.5), 3.0);
        const Eigen::VectorXd b = test::describe_frame(d, moved);
        const Eigen::VectorXd c = test::describe_frame(d, test::relabelled(moved));
        INFO("angle " << angle << ": moved " << (a - b).norm() << ", relabelled " << (a - c).norm());
        CHECK((a - b).norm() < 1e-4 * a.norm());
        // Shepard's samples are drawn face by face: another face order draws other samples.
        CHECK((a - c).norm() < (mapping == TemplateMapping::Shepard ? 2e-2 : 1e-4) * a.norm());
      }
      of_shapes.push_back(a);
    }
    // ... while different shapes differ.
    CHECK((of_shapes[0] - of_shapes[1]).norm() > 0.02);
    CHECK((of_shapes[1] - of_shapes[2]).norm() > 0.02);
  }
}

TEST_CASE("template descriptors: several templates concatenate, and the basis is made once per run") {
  const TriangleSoup first = test::template_blob();
  const TemplateDescriptor combined(TemplateDescriptor::Source::Combined, TemplateMapping::MeanValue);
  const auto reference = RunContext::from_first_frame(first);
  const TriangleSoup second = test::template_bent_torus();  // a FrameContext refers to its mesh
  const FrameContext frame0(first, 0, 1, reference), frame1(second, 1, 2, reference);
  const Eigen::VectorXd c = combined.compute(frame1);
  REQUIRE(c.size() == 40);
  const TemplateDescriptor sphere(TemplateDescriptor::Source::Sphere, TemplateMapping::MeanValue);
  const TemplateDescriptor own(TemplateDescriptor::Source::FirstFrame, TemplateMapping::MeanValue);
  CHECK((c.head(20) - sphere.compute(frame1)).norm() < 1e-12);
  CHECK((c.tail(20) - own.compute(frame1)).norm() < 1e-12);
  CHECK(combined.templates(frame0) == combined.templates(frame1));  // the same prepared templates
  CHECK((*combined.templates(frame0))[1].mesh.V.rows() <= 500);
  // Each template is prepared once for the run, whatever the mapping and for combined descriptors
  // too: the sphere and the first frame, two preparations for the three descriptors above.
  for (const TemplateMapping mapping : {TemplateMapping::Projection, TemplateMapping::Shepard, TemplateMapping::Nearest})
    TemplateDescriptor(TemplateDescriptor::Source::Combined, mapping).compute(frame1);
  CHECK(reference->made_products<PreparedTemplate>().size() == 2);
}

TEST_CASE("template descriptors: parameters, the weighted distance and errors naming the file") {
  const auto d = make_descriptor("template-sphere-mvc");
  CHECK(d->name() == "template-sphere-mvc");
  d->set_parameter("coefficients", "8");
  const Eigen::VectorXd plain = test::describe_frame(*d, test::template_blob());
  CHECK(plain.size() == 8);
  d->set_parameter("heat_time", "0.5");
  const Eigen::VectorXd weighted = test::describe_frame(*d, test::template_blob());
  const TriangleSoup blob = test::template_blob();
  const auto* concrete = dynamic_cast<const TemplateDescriptor*>(d.get());
  REQUIRE(concrete);
  const Eigen::VectorXd lambda = (*concrete->templates(FrameContext(blob, 0, 7, 1.0)))[0].basis.values;
  CHECK(lambda[1] == Approx(2.0).epsilon(0.03));  // l(l + 1) on the normalised (unit-variance) sphere
  for (int i = 0; i < 8; ++i) CHECK(weighted[i] == Approx(plain[i] * std::exp(-0.25 * lambda[i])).margin(1e-12));
  CHECK_THROWS_WITH(d->set_parameter("template", "/nonexistent/bear.obj"), Contains("/nonexistent/bear.obj"));
  CHECK_THROWS_WITH(d->set_parameter("template", "sphere,notes.txt"), Contains("notes.txt"));
  CHECK_THROWS_WITH(d->set_parameter("feature", "6"), Contains("one of distance|mean-curvature"));
  CHECK_THROWS_WITH(d->set_parameter("template", "sphere,,sphere"), Contains("empty item"));
  d->set_parameter("template", "sphere,sphere");
  CHECK(test::describe_frame(*d, test::template_blob()).size() == 16);
  d->set_parameter("basis", "pca");
  CHECK_THROWS_WITH(test::describe_frame(*d, test::template_blob()), Contains("pca_sample"));
}

TEST_CASE("template descriptors from a mesh file, and a PCA basis learned from sample frames") {
  const std::string dir = test::fresh_directory("template-files");
  const auto write_obj = [](const std::string& path, const TriangleSoup& mesh) {
    std::string text;
    for (Eigen::Index i = 0; i < mesh.V.rows(); ++i)
      text += "v " + std::to_string(mesh.V(i, 0)) + " " + std::to_string(mesh.V(i, 1)) + " " + std::to_string(mesh.V(i, 2)) + "\n";
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
      text += "f " + std::to_string(mesh.F(f, 0) + 1) + " " + std::to_string(mesh.F(f, 1) + 1) + " " +
              std::to_string(mesh.F(f, 2) + 1) + "\n";
    test::write_text(path, text);
  };
  write_obj(dir + "/blob.obj", test::template_blob());
  const auto d = make_descriptor("template-sphere-mvc");
  d->set_parameter("template", dir + "/blob.obj");
  const Eigen::VectorXd own = test::describe_frame(*d, test::template_blob());
  CHECK((own - unit_vector(20)).cwiseAbs().maxCoeff() < 1e-4);  // the file holds 6 decimals
  // PCA: sample frames are deformed blobs; the first frames' own mapped functions span the basis.
  const std::string sample = dir + "/sample";
  for (int k = 0; k < 6; ++k) {
    TriangleSoup mesh = test::template_blob();
    for (Eigen::Index i = 0; i < mesh.V.rows(); ++i)
      mesh.V(i, k % 3) *= 1.0 + 0.15 * std::sin((k + 1) * mesh.V(i, (k + 1) % 3));
    write_obj(sample + "-" + std::to_string(k) + ".obj", mesh);
  }
  std::string list;
  for (int k = 0; k < 6; ++k) list += (k ? "," : "") + sample + "-" + std::to_string(k) + ".obj";
  const auto pca = make_descriptor("template-sphere-mvc");
  pca->set_parameter("basis", "pca");
  pca->set_parameter("pca_sample", list);
  const Eigen::VectorXd c = test::describe_frame(*pca, test::template_blob());
  CHECK(c.size() == 5);  // 6 centred samples: rank 5
  CHECK(c.allFinite());
}

TEST_CASE("template descriptors from the command line: a run, and a template file that cannot be read") {
  const std::string dir = test::fresh_directory("template-cli");
  std::filesystem::create_directories(dir + "/frames");
  test::write_breathing_sequence(dir + "/frames", 4);
  std::string output;
  CHECK(test::run_cli(dir + "/frames -o " + dir + "/out -d template-sphere-projection,template-combined-shepard",
                      &output) == 0);
  INFO(output);
  CHECK(test::read_text(dir + "/out/run.json").find("\"template\": []") != std::string::npos);
  CHECK_FALSE(test::read_text(dir + "/out/template-combined-shepard.npy").empty());
  CHECK(test::run_cli(dir + "/frames -o " + dir + "/bad -d template-sphere-mvc -p template-sphere-mvc.template=" + dir +
                          "/missing.obj",
                      &output) != 0);
  CHECK_THAT(output, Contains(dir + "/missing.obj"));
  // Several templates on the command line: commas separate them, in -p as everywhere (a comma
  // starts a new assignment only before NAME.field=).
  CHECK(test::run_cli(dir + "/frames -o " + dir + "/two -d template-sphere-projection,d1 -p " +
                          "template-sphere-projection.template=sphere,first-frame,d1.samples=1000",
                      &output) == 0);
  const auto run = nlohmann::json::parse(test::read_text(dir + "/two/run.json"));
  for (const auto& descriptor : run["descriptors"]) {
    if (descriptor["name"] == "d1") CHECK(descriptor["parameters"]["samples"] == 1000);
    if (descriptor["name"] == "template-sphere-projection")
      CHECK(descriptor["parameters"]["template"] == nlohmann::json::array({"sphere", "first-frame"}));
  }
}

TEST_CASE("template diffusion wavelets: orthonormal, coarse to fine, smooth functions in few coefficients") {
  const TriangleSoup sphere = icosphere(2);  // 162 vertices
  const TemplateBasis all = diffusion_wavelet_basis(sphere, 1000);
  const Eigen::Index n = sphere.V.rows();
  REQUIRE(all.vectors.cols() == n);  // a complete basis of the functions on the vertices
  const Eigen::MatrixXd gram = all.vectors.transpose() * all.B.asDiagonal() * all.vectors;
  CHECK((gram - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff() < 1e-8);
  for (Eigen::Index i = 1; i < n; ++i) CHECK(all.values[i] <= all.values[i - 1]);  // levels decrease
  CHECK(all.values[0] > 3.0);
  CHECK(all.values[n - 1] == 0.0);
  // Energy of a smooth function (x, a first harmonic) and of a rough one (alternating signs)
  // in the first 20 coefficients: the coarse levels hold the smooth one.
  Eigen::VectorXd smooth = sphere.V.col(0), rough(n);
  for (Eigen::Index i = 0; i < n; ++i) rough[i] = (i % 2 ? 1.0 : -1.0);
  const auto share = [&](const Eigen::VectorXd& f) {
    const Eigen::VectorXd c = all.vectors.transpose() * all.B.cwiseProduct(f);
    return c.head(20).squaredNorm() / c.squaredNorm();
  };
  INFO("smooth " << share(smooth) << ", rough " << share(rough));
  CHECK(share(smooth) > 0.95);
  CHECK(share(rough) < 0.3);
  // The constant is (almost) the coarsest scaling function.
  CHECK(share(Eigen::VectorXd::Ones(n)) > 0.99);
  // As a descriptor basis: m = 20 values, level weighting e^(t l / 2).
  const auto d = make_descriptor("template-sphere-mvc");
  d->set_parameter("basis", "wavelet");
  const Eigen::VectorXd plain = test::describe_frame(*d, test::template_blob());
  CHECK(plain.size() == 20);
  d->set_parameter("level_weight", "0.3");
  const Eigen::VectorXd weighted = test::describe_frame(*d, test::template_blob());
  const auto* concrete = dynamic_cast<const TemplateDescriptor*>(d.get());
  const TriangleSoup blob = test::template_blob();
  const Eigen::VectorXd levels = (*concrete->templates(FrameContext(blob, 0, 7, 1.0)))[0].basis.values;
  for (int i = 0; i < 20; ++i) CHECK(weighted[i] == Approx(plain[i] * std::exp(0.15 * levels[i])).margin(1e-12));
}

TEST_CASE("template feature functions: curvatures and normal components through the same interface") {
  // On the (normalised) icosphere as its own template: H and K are constant (1/r, 1/r^2), so the
  // descriptor is (1, 0, ..., 0); the normal's x component with divide=false is x / r, a first
  // harmonic: all its energy in the three l = 1 coefficients.
  const TriangleSoup sphere = icosphere(3);
  for (const char* feature : {"mean-curvature", "gaussian-curvature"}) {
    INFO("feature " << feature);
    const auto d = make_descriptor("template-sphere-mvc");
    d->set_parameter("feature", feature);
    const Eigen::VectorXd c = test::describe_frame(*d, sphere);
    CHECK((c - unit_vector(20)).cwiseAbs().maxCoeff() < 1e-6);
    // and differs on another shape
    CHECK((test::describe_frame(*d, test::template_blob()) - unit_vector(20)).norm() > 0.05);
  }
  const auto normal = make_descriptor("template-sphere-projection");
  normal->set_parameter("feature", "normal-x");
  CHECK_THROWS_WITH(test::describe_frame(*normal, sphere), Contains("divide=false"));
  normal->set_parameter("divide", "false");
  const Eigen::VectorXd c = test::describe_frame(*normal, sphere);
  INFO(c.transpose());
  CHECK(std::abs(c[0]) < 1e-3);
  CHECK(c.segment(1, 3).squaredNorm() > 0.99 * c.squaredNorm());
}

TEST_CASE("template nearest-point mapping: the closest point of a box, the template's own descriptor") {
  // Distance feature at the nearest surface point of an axis-aligned box (half-sides h) to an
  // outside point p: |clamp(p, -h, h)|.
  const Eigen::Vector3d h(1.0, 0.7, 0.4);
  const TriangleSoup b = box(2.0 * h, 5);
  Vertices points(5, 3);
  points << 2.0, 0.3, 0.1, -1.5, 1.2, -0.9, 0.2, -0.1, 3.0, 0.35, 0.9, 0.05, 1.3, -0.8, 0.6;
  MappingOptions options;
  options.mapping = TemplateMapping::Nearest;
  const Eigen::VectorXd mapped = map_feature(b, feature_function(b, TemplateFeature::DistanceToCentre), points, options);
  for (Eigen::Index q = 0; q < points.rows(); ++q) {
    const Eigen::Vector3d p = points.row(q).transpose();
    const Eigen::Vector3d closest = p.cwiseMax(-h).cwiseMin(h);
    INFO("point " << p.transpose());
    CHECK(mapped[q] == Approx(closest.norm()).epsilon(1e-12));
  }
  const Eigen::VectorXd own = test::describe_frame(*make_descriptor("template-sphere-nearest"), icosphere(3));
  CHECK((own - unit_vector(20)).cwiseAbs().maxCoeff() < 1e-12);
  // Rigid motion: the same descriptor.
  const auto d = make_descriptor("template-sphere-nearest");
  const TriangleSoup blob = test::template_blob();
  const Eigen::VectorXd a = test::describe_frame(*d, blob);
  const Eigen::VectorXd moved = test::describe_frame(
      *d, test::relabelled(transformed(blob, test::some_rotation(1.1), Eigen::Vector3d(0.5, 2.0, -1.0), 0.3)));
  CHECK((a - moved).norm() < 1e-6 * a.norm());
  CHECK((a - unit_vector(20)).norm() > 0.05);
}

TEST_CASE("template curvature and normal features do not depend on the winding of a closed frame") {
  // A closed frame wound inwards (every face reversed) is the same surface: the curvature
  // estimate orients it outwards, so H, K and the normal components, and so the descriptor,
  // must be those of the frame as wound outwards.
  const TriangleSoup blob = test::template_blob();
  TriangleSoup inside_out = blob;
  inside_out.F.col(1).swap(inside_out.F.col(2));
  for (const char* feature : {"mean-curvature", "gaussian-curvature", "normal-x", "normal-y", "normal-z"}) {
    for (const char* name : {"template-sphere-mvc", "template-sphere-projection"}) {
      INFO(name << " feature " << feature);
      const auto d = make_descriptor(name);
      d->set_parameter("feature", feature);
      if (std::string(feature).rfind("normal", 0) == 0) d->set_parameter("divide", "false");
      const Eigen::VectorXd outward = test::describe_frame(*d, blob);
      const Eigen::VectorXd inward = test::describe_frame(*d, inside_out);
      // Equal up to the rounding of sums taken in another face order; a winding that leaked
      // through would flip the sign of H and of the normals.
      CHECK((outward - inward).cwiseAbs().maxCoeff() <= 1e-7 * std::max(1.0, outward.cwiseAbs().maxCoeff()));
    }
  }
}
