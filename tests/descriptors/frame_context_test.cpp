#include <tbb/parallel_for.h>

#include <atomic>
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
}  // namespace

TEST_CASE("a shared intermediate is made once per frame, whatever the number of requests and threads") {
  const TriangleSoup mesh = icosphere(1);
  const FrameContext frame(mesh, 3, 9, RunReference::from_first_frame(mesh));
  std::atomic<int> made{0};
  tbb::parallel_for(0, 64, [&](int) {
    const auto& shared = frame.shared<ExpensiveIntermediate>([&](const FrameContext& f) {
      ++made;
      return ExpensiveIntermediate{f.total_area()};
    });
    CHECK(shared.value == Approx(frame.total_area()));
  });
  CHECK(made == 1);
  CHECK(frame.shared<OtherIntermediate>([](const FrameContext&) { return OtherIntermediate{5}; }).value == 5);
  CHECK(made == 1);
}

TEST_CASE("a failed intermediate is tried again on the next request") {
  const TriangleSoup mesh = icosphere(0);
  const FrameContext frame(mesh, 0, 1, 2.0);
  CHECK_THROWS(frame.shared<OtherIntermediate>([](const FrameContext&) -> OtherIntermediate { throw 1; }));
  CHECK(frame.shared<OtherIntermediate>([](const FrameContext&) { return OtherIntermediate{2}; }).value == 2);
}

TEST_CASE("the run reference is rigid-motion invariant in length and records the first frame's extent") {
  const TriangleSoup cube = box(Eigen::Vector3d(1, 2, 3), 2);
  const RunReference reference = RunReference::from_first_frame(cube, Axis::Z);
  CHECK(reference.length == Approx(std::sqrt(14.0)));
  CHECK(reference.first_frame_extent.isApprox(Eigen::Vector3d(1, 2, 3)));
  CHECK(reference.up_axis == Axis::Z);
}
