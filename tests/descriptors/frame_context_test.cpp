#include <tbb/parallel_for.h>

#include <atomic>
#include <stdexcept>
#include <catch2/catch.hpp>

#include "seqsim/descriptors/frame_context.hpp"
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
