// The spectral descriptors (OPERATOR-SIGNATURE-ENCODING): names, parameters, sizes, invariances,
// the run-level dictionary from the first frame, determinism in the pipeline.

#include <tbb/global_control.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "descriptor_checks.hpp"
#include "seqsim/core/error.hpp"
#include "seqsim/descriptors/registry.hpp"
#include "seqsim/descriptors/spectral_descriptors.hpp"
#include "seqsim/geometry/primitives.hpp"
#include "seqsim/io/npy.hpp"
#include "seqsim/io/obj_writer.hpp"
#include "test_support.hpp"

using namespace seqsim;

namespace {

/// A bumpy ellipsoid; \p phase moves the bumps (a different "pose" of the same kind of shape).
TriangleSoup bumpy(double phase = 0.0, int subdivisions = 3) {
  TriangleSoup mesh = icosphere(subdivisions, 1.0);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    const Eigen::Vector3d p = mesh.V.row(v).transpose();
    const double bump = 1.0 + 0.15 * std::sin(3.0 * p.x() + 1.0 + phase) * std::cos(2.0 * p.y()) + 0.1 * p.z() * p.z();
    mesh.V.row(v) = (bump * Eigen::Vector3d(p.x(), 0.8 * p.y(), 0.6 * p.z())).transpose();
  }
  return mesh;
}

/// A descriptor with a small dictionary so that tests stay fast.
std::unique_ptr<Descriptor> small(const std::string& name) {
  auto d = make_spectral_descriptor(name);
  d->set_parameter("eigenpairs", "40");
  for (const ParameterValue& p : d->parameters()) {
    if (p.name == "components") d->set_parameter("components", "6");
    if (p.name == "samples") d->set_parameter("samples", "30");
    if (p.name == "frequencies") d->set_parameter("frequencies", "10");
  }
  return d;
}

double relative_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / std::max(1e-300, a.norm());
}

const std::vector<std::string> sample_names = {"lbo-hks-fv", "klbo-sihks-sv", "lbo-wks-moments", "klbo-iwks-fv",
                                               "klbo-wks-sv", "lbo-iwks-moments"};

}  // namespace

TEST_CASE("the family has 24 names, each with its own documented parameters") {
  const auto names = spectral_descriptor_names();
  CHECK(names.size() == 24);
  CHECK(names.front() == "lbo-hks-fv");
  CHECK(std::find(names.begin(), names.end(), "klbo-iwks-fv") != names.end());
  CHECK(std::find(names.begin(), names.end(), "lbo-wks-sv") != names.end());
  for (const std::string& name : names) {
    INFO(name);
    const auto d = make_spectral_descriptor(name);
    CHECK(d->name() == name);
    CHECK_FALSE(d->citation().empty());
    std::vector<std::string> fields;
    for (const ParameterValue& p : d->parameters()) {
      CHECK_FALSE(p.doc.empty());
      CHECK(p.value == p.default_value);
      fields.push_back(p.name);
    }
    const auto has = [&](const char* f) { return std::find(fields.begin(), fields.end(), f) != fields.end(); };
    CHECK(has("eigenpairs"));
    CHECK(has("kinetic_epsilon") == (name.rfind("klbo", 0) == 0));
    CHECK(has("beta") == (name.find("-iwks-") != std::string::npos));
    CHECK(has("frequencies") == (name.find("-sihks-") != std::string::npos));
    CHECK(has("components") == (name.find("-moments") == std::string::npos));
    CHECK(has("improved") == (name.find("-fv") != std::string::npos));
  }
  CHECK_THROWS_AS(make_spectral_descriptor("lbo-xks-fv"), OptionError);
  auto d = make_spectral_descriptor("lbo-hks-fv");
  CHECK_THROWS_WITH(d->set_parameter("eigenpairs", "2"), Catch::Matchers::Contains("lbo-hks-fv.eigenpairs"));
  CHECK_THROWS_AS(d->set_parameter("beta", "1"), OptionError);  // not an HKS parameter
  // The registry lists the family when it is registered.
  const auto registered = descriptor_names();
  if (std::find(registered.begin(), registered.end(), "lbo-hks-fv") != registered.end())
    for (const std::string& name : names) CHECK(make_descriptor(name)->name() == name);
}

TEST_CASE("encodings have the documented sizes: FV 2DK, SV K(D+1), moments 2D") {
  const TriangleSoup mesh = bumpy();
  CHECK(test::describe_frame(*small("lbo-hks-fv"), mesh).size() == 2 * 30 * 6);
  CHECK(test::describe_frame(*small("lbo-hks-sv"), mesh).size() == 6 * (30 + 1));
  CHECK(test::describe_frame(*small("lbo-hks-moments"), mesh).size() == 2 * 30);
  CHECK(test::describe_frame(*small("klbo-sihks-fv"), mesh).size() == 2 * 10 * 6);
  CHECK(test::describe_frame(*small("klbo-sihks-moments"), mesh).size() == 2 * 10);
  // Defaults: k = 100, 100 samples, K = 38.
  CHECK(test::describe_frame(*make_spectral_descriptor("lbo-wks-fv"), mesh).size() == 2 * 100 * 38);
}

TEST_CASE("spectral descriptors are invariant to rigid motion, vertex relabelling and uniform scale of the run") {
  // A two-frame run (the dictionary and grid come from the first frame), and the same run moved,
  // scaled and relabelled as a whole: the second frame's descriptor must not change.
  const TriangleSoup first = bumpy(0.0), second = bumpy(0.4);
  const auto moved = [](const TriangleSoup& m) { return transformed(m, test::some_rotation(), Eigen::Vector3d(1, -2, 0.5)); };
  const auto scaled = [](const TriangleSoup& m) {
    return transformed(m, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 3.0);
  };
  const auto relabel = [](const TriangleSoup& m) { return test::relabelled(m); };
  const auto in_run = [](const Descriptor& d, const TriangleSoup& a, const TriangleSoup& b) {
    return d.compute(FrameContext(b, 1, 3, RunContext::from_first_frame(a)));
  };
  for (const std::string& name : sample_names) {
    INFO(name);
    const auto d = small(name);
    const Eigen::VectorXd v = in_run(*d, first, second);
    REQUIRE(v.allFinite());
    CHECK(v.norm() > 1e-6);
    CHECK(relative_difference(v, in_run(*d, moved(first), moved(second))) < 1e-6);
    CHECK(relative_difference(v, in_run(*d, scaled(first), scaled(second))) < 1e-6);
    CHECK(relative_difference(v, in_run(*d, relabel(first), relabel(second))) < 1e-6);
  }
}

TEST_CASE("a Fisher vector of the dictionary's own frame vanishes (the likelihood gradient at its maximum)") {
  const TriangleSoup mesh = bumpy();
  const Eigen::VectorXd fv = test::describe_frame(*small("lbo-wks-fv"), mesh);
  const Eigen::VectorXd other = small("lbo-wks-fv")->compute(FrameContext(bumpy(0.4), 1, 3, RunContext::from_first_frame(mesh)));
  CHECK(fv.norm() < 1e-6 * other.norm());
}

TEST_CASE("the dictionary comes from the run's first frame and an explicit one replaces it") {
  const TriangleSoup first = bumpy(0.0), second = bumpy(0.7);
  const auto reference = RunContext::from_first_frame(first);
  for (const std::string name : {"klbo-iwks-fv", "lbo-sihks-sv"}) {
    INFO(name);
    const auto d = small(name);
    const FrameContext later(second, 1, 5, reference);
    const Eigen::VectorXd in_run = d->compute(later);
    // The same as encoding with a dictionary learned explicitly from the first frame.
    auto explicit_d = small(name);
    auto* user = dynamic_cast<SpectralDictionaryUser*>(explicit_d.get());
    REQUIRE(user != nullptr);
    user->set_dictionary(learn_spectral_dictionary(*explicit_d, {first}));
    CHECK(relative_difference(in_run, explicit_d->compute(FrameContext(second, 1, 5, reference))) < 1e-12);
    // A frame that is its own run's first frame gets another dictionary and another vector.
    const Eigen::VectorXd alone = test::describe_frame(*d, second);
    CHECK(relative_difference(in_run, alone) > 1e-3);
    // A dictionary of the wrong dimension is refused.
    auto other = small(name);
    other->set_parameter("samples", "20");
    if (std::string(name).find("sihks") != std::string::npos) other->set_parameter("frequencies", "7");
    dynamic_cast<SpectralDictionaryUser*>(other.get())->set_dictionary(user->dictionary());
    CHECK_THROWS_WITH(other->compute(later), Catch::Matchers::Contains("dimensions"));
  }
  CHECK_THROWS_AS(learn_spectral_dictionary(*small("lbo-hks-moments"), {first}), OptionError);
}

TEST_CASE("preparing the run makes the first frame's dictionary, and the vectors do not change") {
  const TriangleSoup first = bumpy(0.0), second = bumpy(0.7);
  for (const std::string name : {"klbo-iwks-fv", "lbo-sihks-sv", "lbo-wks-moments"}) {
    INFO(name);
    const auto d = small(name);
    const auto prepared = RunContext::from_first_frame(first), unprepared = RunContext::from_first_frame(first);
    d->prepare_run(prepared->first_frame());
    // An encoding's dictionary is made; the moments need none.
    CHECK(prepared->made_products<GaussianMixture>().size() == (name.find("moments") == std::string::npos ? 1u : 0u));
    CHECK(unprepared->made_products<GaussianMixture>().empty());
    const Eigen::VectorXd a = d->compute(FrameContext(second, 1, 5, prepared));
    const Eigen::VectorXd b = d->compute(FrameContext(second, 1, 5, unprepared));
    CHECK(a == b);
    CHECK(prepared->made_products<GaussianMixture>().size() == unprepared->made_products<GaussianMixture>().size());
  }
}

TEST_CASE("dictionaries learned together equal those learned one by one, and refuse the moments") {
  const std::vector<TriangleSoup> meshes = {bumpy(0.3, 2), bumpy(0.9, 2), bumpy(1.5, 2)};
  const auto a = small("klbo-iwks-fv"), b = small("lbo-sihks-sv"), c = small("klbo-wks-sv");
  const auto together = learn_spectral_dictionaries({a.get(), b.get(), c.get()}, meshes);
  REQUIRE(together.size() == 3);
  const Descriptor* each[] = {a.get(), b.get(), c.get()};
  for (std::size_t i = 0; i < 3; ++i) {
    INFO(each[i]->name());
    const auto alone = learn_spectral_dictionary(*each[i], meshes);
    CHECK(together[i]->means == alone->means);
    CHECK(together[i]->variances == alone->variances);
    CHECK(together[i]->weights == alone->weights);
  }
  CHECK_THROWS_AS(learn_spectral_dictionaries({a.get(), small("lbo-hks-moments").get()}, meshes), OptionError);
  CHECK_THROWS_AS(learn_spectral_dictionaries({a.get()}, {}), OptionError);
  CHECK(uses_spectral_dictionary(*a));
  CHECK_FALSE(uses_spectral_dictionary(*small("klbo-iwks-moments")));
  CHECK_FALSE(uses_spectral_dictionary(*make_descriptor("d2")));
}

TEST_CASE("frames of one run share the eigen solve and the encodings separate different shapes") {
  const TriangleSoup a = bumpy(0.0), b = bumpy(0.05), c = box(Eigen::Vector3d(1.0, 0.7, 0.4), 12);
  const auto reference = RunContext::from_first_frame(a);
  const auto d = small("klbo-wks-fv");
  const FrameContext fa(a, 0, 1, reference), fb(b, 1, 1, reference), fc(c, 2, 1, reference);
  const Eigen::VectorXd va = d->compute(fa), vb = d->compute(fb), vc = d->compute(fc);
  CHECK((va - vb).norm() < (va - vc).norm());
  // The eigenbasis is made once per frame and operator: a second descriptor reuses it.
  const OperatorEigenbasis* basis = &frame_eigenbasis(fa, SpectralOperator::KLBO, 40);
  small("klbo-hks-sv")->compute(fa);
  CHECK(&frame_eigenbasis(fa, SpectralOperator::KLBO, 40) == basis);
}

TEST_CASE("spectral descriptors in the pipeline: same matrices on 1 and 2 threads") {
  const std::string dir = test::fresh_directory("spectral-frames");
  for (int k = 0; k < 4; ++k) write_obj(dir + "/frame_" + std::to_string(k) + ".obj", bumpy(0.2 * k, 2));
  const std::string params = " -p lbo-hks-fv.components=4,lbo-hks-fv.eigenpairs=30,klbo-iwks-sv.components=4"
                             " -p klbo-iwks-sv.eigenpairs=30,lbo-wks-moments.eigenpairs=30 -q";
  const std::string out1 = test::fresh_directory("spectral-out1"), out2 = test::fresh_directory("spectral-out2");
  std::string log;
  REQUIRE(test::run_cli(dir + " -o " + out1 + " -d lbo-hks-fv,klbo-iwks-sv,lbo-wks-moments -j 1" + params, &log) == 0);
  REQUIRE(test::run_cli(dir + " -o " + out2 + " -d lbo-hks-fv,klbo-iwks-sv,lbo-wks-moments -j 2" + params, &log) == 0);
  for (const std::string name : {"lbo-hks-fv", "klbo-iwks-sv", "lbo-wks-moments"}) {
    INFO(name << ": " << log);
    const MatrixXfRowMajor m1 = read_npy(out1 + "/" + name + ".npy"), m2 = read_npy(out2 + "/" + name + ".npy");
    REQUIRE(m1.rows() == 4);
    CHECK(m1 == m2);
    CHECK(m1(0, 1) > 0.0f);
  }
  CHECK(read_npy(out1 + "/lbo-hks-fv.features.npy").cols() == 2 * 100 * 4);
  CHECK(read_npy(out1 + "/klbo-iwks-sv.features.npy").cols() == 4 * 101);
}
