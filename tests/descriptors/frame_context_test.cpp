#include <tbb/parallel_for.h>

#include <atomic>
#include <stdexcept>
#include <catch2/catch.hpp>

#include "seqsim/descriptors/descriptor.hpp"
#include "seqsim/descriptors/frame_context.hpp"
#include "seqsim/descriptors/gaussian_mixture.hpp"
#include "seqsim/descriptors/registry.hpp"
#include "seqsim/descriptors/spectral_descriptors.hpp"
#include "seqsim/geometry/primitives.hpp"

using namespace seqsim;

namespace {
struct ExpensiveIntermediate {
  double value;
};
struct OtherIntermediate {
  int value;
};
double first_frame_area(const TriangleSoup& mesh) { return face_areas(mesh).sum(); }
}  // namespace

TEST_CASE("a shared intermediate is made once per frame, whatever the number of requests and threads") {
  const TriangleSoup mesh = icosphere(1);
  const FrameContext frame(mesh, 3, 9, RunContext::from_first_frame(mesh));
  std::atomic<int> made{0};
  tbb::parallel_for(0, 64, [&](int) {
    const auto& shared = frame.product<ExpensiveIntermediate>("", [&, &f = frame] {
      ++made;
      return ExpensiveIntermediate{f.total_area()};
    });
    CHECK(shared.value == Approx(frame.total_area()));
  });
  CHECK(made == 1);
  CHECK(frame.product<OtherIntermediate>("", [] { return OtherIntermediate{5}; }).value == 5);
  CHECK(made == 1);
}

TEST_CASE("a failed product fails every request for it, and only that product") {
  // One rule for every cache: makers are deterministic, so a retry would fail the same way.
  const TriangleSoup mesh = icosphere(0);
  const FrameContext frame(mesh, 0, 1, 2.0);
  int attempts = 0;
  const auto failing = [&] () -> OtherIntermediate {
    ++attempts;
    throw std::runtime_error("cannot");
  };
  CHECK_THROWS_WITH(frame.product<OtherIntermediate>("a", failing), "cannot");
  CHECK_THROWS_WITH(frame.product<OtherIntermediate>("a", [] { return OtherIntermediate{2}; }), "cannot");
  CHECK(attempts == 1);
  // Another key, or another type with the same key, is another product.
  CHECK(frame.product<OtherIntermediate>("b", [] { return OtherIntermediate{3}; }).value == 3);
  CHECK(frame.product<ExpensiveIntermediate>("a", [] { return ExpensiveIntermediate{4.0}; }).value == 4.0);
}

TEST_CASE("a run-level product is made once for all frames of a run, and again for another run") {
  const TriangleSoup first = icosphere(1), other = icosphere(2);
  const auto run = RunContext::from_first_frame(first);
  const FrameContext a(first, 0, 1, run), b(other, 1, 2, run);
  std::atomic<int> made{0};
  const auto learn = [&] {
    ++made;
    return ExpensiveIntermediate{run->first_frame().total_area()};
  };
  CHECK(a.run().product<ExpensiveIntermediate>("dictionary", learn).value == Approx(first_frame_area(first)));
  CHECK(b.run().product<ExpensiveIntermediate>("dictionary", learn).value == Approx(first_frame_area(first)));
  CHECK(made == 1);
  CHECK(&a.run().first_frame() == &b.run().first_frame());
  CHECK(b.run().first_frame().frame_index() == 0);
  const auto second_run = RunContext::from_first_frame(other);
  const FrameContext c(first, 0, 1, second_run);
  CHECK(c.run().product<ExpensiveIntermediate>("dictionary", [&] {
    ++made;
    return ExpensiveIntermediate{second_run->first_frame().total_area()};
  }).value == Approx(first_frame_area(other)));
  CHECK(made == 2);
}

TEST_CASE("a run-level product provided by another run is taken as made, and listed with its key") {
  const TriangleSoup first = icosphere(1);
  const auto maker = RunContext::from_first_frame(first), taker = RunContext::from_first_frame(first);
  std::atomic<int> made{0};
  const auto learn = [&] {
    ++made;
    return ExpensiveIntermediate{maker->first_frame().total_area()};
  };
  maker->product<ExpensiveIntermediate>("dictionary:a", learn);
  maker->product<ExpensiveIntermediate>("dictionary:b", learn);
  CHECK_THROWS(maker->product<ExpensiveIntermediate>("broken", []() -> ExpensiveIntermediate {
    throw std::runtime_error("no");
  }));
  const auto listed = maker->made_products<ExpensiveIntermediate>();  // the failed one is not
  REQUIRE(listed.size() == 2);
  CHECK(listed[0].first == "dictionary:a");
  CHECK(listed[1].first == "dictionary:b");
  CHECK(maker->made_products<int>().empty());
  for (const auto& [key, product] : listed) taker->provide_product<ExpensiveIntermediate>(key, *product);
  CHECK(taker->product<ExpensiveIntermediate>("dictionary:a", learn).value == Approx(first_frame_area(first)));
  CHECK(made == 2);  // not made again
  taker->provide_product<ExpensiveIntermediate>("dictionary:a", ExpensiveIntermediate{-1.0});
  CHECK(taker->product<ExpensiveIntermediate>("dictionary:a", learn).value == Approx(first_frame_area(first)));
}

TEST_CASE("the run reference is rigid-motion invariant in length and records the first frame's extent") {
  const TriangleSoup cube = box(Eigen::Vector3d(1, 2, 3), 2);
  const RunReference reference = RunReference::from_first_frame(cube, Axis::Z);
  CHECK(reference.length == Approx(std::sqrt(14.0)));
  CHECK(reference.first_frame_extent.isApprox(Eigen::Vector3d(1, 2, 3)));
  CHECK(reference.up_axis == Axis::Z);
}

namespace {

struct ScaledAreaParameters {
  double scale = 1.0;
};
void describe(ParameterList& list, ScaledAreaParameters& p) {
  list.real("scale", p.scale, Range::positive(), "factor on the area");
}

/// The frame's area times its scale, counting its computations.
class ScaledAreaDescriptor : public DescriptorWithParameters<ScaledAreaParameters> {
 public:
  explicit ScaledAreaDescriptor(std::atomic<int>& computed)
      : DescriptorWithParameters(ScaledAreaParameters{}, Metric::L1), computed_(computed) {}
  std::string_view name() const override { return "scaled-area"; }
  std::string_view summary() const override { return "area times a scale"; }
  std::string_view citation() const override { return "a test"; }
  Metric default_metric() const override { return Metric::L1; }
  Invariance invariance() const override { return {}; }
  Eigen::VectorXd compute(const FrameContext& frame) const override {
    ++computed_;
    return Eigen::VectorXd::Constant(1, params_.scale * frame.total_area());
  }

 private:
  std::atomic<int>& computed_;
};

}  // namespace

TEST_CASE("descriptors of one name and settings share a frame's vector, others compute their own") {
  const TriangleSoup mesh = icosphere(1);
  const FrameContext frame(mesh, 0, 1, RunContext::from_first_frame(mesh));
  std::atomic<int> computed{0};
  ScaledAreaDescriptor a(computed), same(computed), scaled(computed), other_metric(computed);
  scaled.set_parameter("scale", "2");
  other_metric.set_metric(Metric::L2);
  CHECK(a.vector_key() == same.vector_key());
  CHECK(a.vector_key() != scaled.vector_key());
  CHECK(a.vector_key() != other_metric.vector_key());
  CHECK(frame_descriptor_vector(frame, a)[0] == Approx(frame.total_area()));
  CHECK(frame_descriptor_vector(frame, same)[0] == Approx(frame.total_area()));
  CHECK(computed == 1);
  CHECK(frame_descriptor_vector(frame, scaled)[0] == Approx(2.0 * frame.total_area()));
  CHECK(computed == 2);
  frame_descriptor_vector(frame, other_metric);
  CHECK(computed == 3);
  // Another frame computes its own.
  const FrameContext next(mesh, 1, 2, RunContext::from_first_frame(mesh));
  frame_descriptor_vector(next, a);
  CHECK(computed == 4);
}

TEST_CASE("a spectral encoding with an attached dictionary shares no vector") {
  const auto descriptor = make_descriptor("lbo-hks-fv");
  CHECK_FALSE(descriptor->vector_key().empty());
  auto* user = dynamic_cast<SpectralDictionaryUser*>(descriptor.get());
  REQUIRE(user != nullptr);
  user->set_dictionary(std::make_shared<GaussianMixture>());
  CHECK(descriptor->vector_key().empty());
}
