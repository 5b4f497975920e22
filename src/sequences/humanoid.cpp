#include "seqsim/sequences/humanoid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "seqsim/core/error.hpp"
#include "seqsim/sequences/body_file.hpp"
#include "seqsim/sequences/level_set_mesher.hpp"
#include "seqsim/sequences/mesh_topology.hpp"
#include "seqsim/sequences/sequence_files.hpp"

namespace seqsim {
namespace {

constexpr double pi = 3.14159265358979323846;
double radians(double degrees) { return degrees * pi / 180.0; }

Eigen::Vector3d mirrored(const Eigen::Vector3d& p) { return {-p.x(), p.y(), p.z()}; }

/// Builds the body in units of its unnormalised height (about 1): segment lengths follow
/// Drillis and Contini's fractions (thigh 0.245, shank 0.246, upper arm 0.186, forearm 0.146,
/// hand 0.108 of the height), slightly shortened where the round caps add length.
HumanoidModel build_body(const BodyProportions& b) {
  HumanoidModel model;
  const double t = b.trunk_thickness, w = b.trunk_width, l = b.limb_thickness, tl = b.trunk_length;
  const double neck_thickness = 0.5 * (t + l);
  const double foot_thickness = 0.5 * (1.0 + l);

  const double leg_spread = radians(4.0);  // slight straddle keeps the thighs apart below the crotch
  const double thigh = 0.235 * b.leg_length, shank = 0.23 * b.leg_length;
  const double ankle_height = 0.046;
  const double hip_height = ankle_height + (thigh + shank) * std::cos(leg_spread);
  const double pelvis_height = hip_height + 0.02 * tl;
  const double spine_height = pelvis_height + 0.08 * tl;
  const double chest_height = spine_height + 0.09 * tl;
  const double neck_height = chest_height + 0.115 * tl;
  const double head_height = neck_height + 0.055 * tl;

  auto& J = model.joints;
  J[index(Joint::pelvis)] = {0.0, pelvis_height, 0.0};
  J[index(Joint::spine)] = {0.0, spine_height, -0.005};
  J[index(Joint::chest)] = {0.0, chest_height, -0.005};
  J[index(Joint::neck)] = {0.0, neck_height, -0.01};
  J[index(Joint::head)] = {0.0, head_height, 0.0};

  const double arm_angle = radians(rest_arm_abduction_degrees);
  const Eigen::Vector3d arm_direction(std::sin(arm_angle), -std::cos(arm_angle), 0.0);
  const Eigen::Vector3d shoulder(0.11 * b.shoulder_width, neck_height - 0.01, -0.01);
  const Eigen::Vector3d elbow = shoulder + 0.18 * b.arm_length * arm_direction;
  const Eigen::Vector3d wrist = elbow + 0.15 * b.arm_length * arm_direction;
  const Eigen::Vector3d hand_tip = wrist + 0.09 * b.arm_length * arm_direction;
  J[index(Joint::left_shoulder)] = shoulder;
  J[index(Joint::left_elbow)] = elbow;
  J[index(Joint::left_wrist)] = wrist;
  J[index(Joint::right_shoulder)] = mirrored(shoulder);
  J[index(Joint::right_elbow)] = mirrored(elbow);
  J[index(Joint::right_wrist)] = mirrored(wrist);

  const Eigen::Vector3d leg_direction(std::sin(leg_spread), -std::cos(leg_spread), 0.0);
  const Eigen::Vector3d hip(0.05 * w, hip_height, 0.0);
  const Eigen::Vector3d knee = hip + thigh * leg_direction;
  const Eigen::Vector3d ankle = knee + shank * leg_direction;
  J[index(Joint::left_hip)] = hip;
  J[index(Joint::left_knee)] = knee;
  J[index(Joint::left_ankle)] = ankle;
  J[index(Joint::right_hip)] = mirrored(hip);
  J[index(Joint::right_knee)] = mirrored(knee);
  J[index(Joint::right_ankle)] = mirrored(ankle);

  auto add = [&model](Joint joint, Eigen::Vector3d a, double ra, Eigen::Vector3d b_end, double rb) {
    model.parts.push_back({RoundCone{a, b_end, ra, rb}, joint});
  };
  // Each side of the trunk is a column of three round cones (pelvis, abdomen, chest); the two
  // columns side by side give the trunk its wide, shallow cross-section.
  for (const double side : {1.0, -1.0}) {
    const auto at = [side](double x, double y, double z) { return Eigen::Vector3d(side * x, y, z); };
    add(Joint::pelvis, at(0.045 * w, pelvis_height - 0.05, 0.0), 0.062 * t, at(0.04 * w, spine_height - 0.02, -0.005),
        0.058 * t);
    add(Joint::spine, at(0.035 * w, spine_height - 0.03, 0.0), 0.058 * t, at(0.045 * w, chest_height - 0.01, -0.005),
        0.062 * t);
    add(Joint::chest, at(0.05 * w, chest_height - 0.02, 0.0), 0.065 * t, at(0.065 * w, neck_height - 0.035, -0.01),
        0.058 * t);
    // Shoulder girdle: from the top of the chest out to the shoulder joint.
    add(Joint::chest, at(0.06 * w, neck_height - 0.02, -0.01), 0.05 * t, at(shoulder.x(), shoulder.y(), shoulder.z()),
        0.042 * l);
  }
  if (b.belly > 0.0) {  // a sphere standing 0.025 out of the front of the abdomen
    const Eigen::Vector3d centre(0.0, spine_height, 0.058 * t + 0.025 - b.belly);
    add(Joint::spine, centre, b.belly, centre, b.belly);
  }
  add(Joint::neck, {0.0, neck_height - 0.015, -0.01}, 0.036 * neck_thickness, {0.0, head_height + 0.015, 0.0},
      0.032 * neck_thickness);
  // Head: a jaw cone leaning forward into the cranium.
  add(Joint::head, {0.0, head_height + 0.025 * b.head_size, 0.02 * b.head_size}, 0.045 * b.head_size,
      {0.0, head_height + 0.07 * b.head_size, 0.0}, 0.052 * b.head_size);

  for (const double side : {1.0, -1.0}) {
    const auto m = [side](const Eigen::Vector3d& p) { return side > 0 ? p : mirrored(p); };
    const bool left = side > 0;
    add(left ? Joint::left_shoulder : Joint::right_shoulder, m(shoulder), 0.042 * l, m(elbow), 0.03 * l);
    add(left ? Joint::left_elbow : Joint::right_elbow, m(elbow), 0.029 * l, m(wrist), 0.021 * l);
    add(left ? Joint::left_wrist : Joint::right_wrist, m(wrist), 0.02 * l, m(hand_tip), 0.016 * l);
    add(left ? Joint::left_hip : Joint::right_hip, m(hip), 0.055 * l, m(knee), 0.034 * l);
    add(left ? Joint::left_knee : Joint::right_knee, m(knee), 0.033 * l, m(ankle), 0.022 * l);
    // Foot: heel to toes along +z, the sole touching y = 0.
    const double heel_radius = 0.022 * foot_thickness, toe_radius = 0.016 * foot_thickness;
    add(left ? Joint::left_ankle : Joint::right_ankle, m({ankle.x(), heel_radius, ankle.z() - 0.02}), heel_radius,
        m({ankle.x() + 0.008, toe_radius, ankle.z() + 0.12}), toe_radius);
  }
  model.blend_radius = 0.02;
  return model;
}

}  // namespace

double HumanoidModel::signed_distance(const Eigen::Vector3d& p) const {
  double distance = std::numeric_limits<double>::infinity();
  for (const BodyPart& part : parts) {
    // A part whose bounding sphere is blend_radius beyond the current value cannot change the
    // smooth minimum (it equals the plain minimum there), so skip its exact distance.
    const RoundCone& c = part.shape;
    const double bound = 0.5 * (c.b - c.a).norm() + std::max(c.radius_a, c.radius_b);
    if ((p - 0.5 * (c.a + c.b)).norm() - bound >= distance + blend_radius) continue;
    distance = smooth_min(distance, seqsim::signed_distance(c, p), blend_radius);
  }
  return distance;
}

double HumanoidModel::joint_distance(Joint joint, const Eigen::Vector3d& p) const {
  double distance = std::numeric_limits<double>::infinity();
  for (const BodyPart& part : parts)
    if (part.joint == joint) distance = std::min(distance, seqsim::signed_distance(part.shape, p));
  return distance;
}

Eigen::AlignedBox3d HumanoidModel::bounds() const {
  Eigen::AlignedBox3d box;
  for (const BodyPart& part : parts) box.extend(bounding_box(part.shape));
  box.min() -= Eigen::Vector3d::Constant(blend_radius);
  box.max() += Eigen::Vector3d::Constant(blend_radius);
  return box;
}

std::vector<std::string> body_names() { return built_in_names(SequenceKind::body); }

std::string body_description(const std::string& body) {
  return parse_body_file(find_sequence_file(body, SequenceKind::body)).description;
}

double lowest_point(const HumanoidModel& model, const std::array<JointTransform, joint_count>& transforms) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const BodyPart& part : model.parts) {
    const JointTransform& moved = transforms[static_cast<std::size_t>(index(part.joint))];
    lowest = std::min({lowest, moved(part.shape.a).y() - part.shape.radius_a, moved(part.shape.b).y() - part.shape.radius_b});
  }
  return lowest;
}

HumanoidModel make_humanoid(const std::string& body, double height) {
  const BodyDefinition shape = parse_body_file(find_sequence_file(body, SequenceKind::body));
  if (!(height >= 0.1 && height <= 100.0))
    throw OptionError("height must be between 0.1 and 100 metres, not " + std::to_string(height));
  HumanoidModel model = build_body(shape.proportions);
  model.body = shape.name;
  model.height = height;

  // Exact normalisation: the lowest and highest skin points are on end spheres of the parts
  // (soles and cranium, away from any blend), so scale and lift those to 0 and height.
  double bottom = std::numeric_limits<double>::infinity(), top = -bottom;
  for (const BodyPart& part : model.parts) {
    const Eigen::AlignedBox3d box = bounding_box(part.shape);
    bottom = std::min(bottom, box.min().y());
    top = std::max(top, box.max().y());
  }
  const double scale = height / (top - bottom);
  const auto place = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d {
    return Eigen::Vector3d(p.x(), p.y() - bottom, p.z()) * scale;
  };
  for (Eigen::Vector3d& joint : model.joints) joint = place(joint);
  for (BodyPart& part : model.parts) {
    part.shape.a = place(part.shape.a);
    part.shape.b = place(part.shape.b);
    part.shape.radius_a *= scale;
    part.shape.radius_b *= scale;
  }
  model.blend_radius *= scale;
  return model;
}

namespace {

/// Measured on the default body: the uniform dual mesh has about this many vertices per
/// (height / voxel)^2; only the first guess uses it, later passes correct from the counts.
constexpr double vertices_per_squared_voxels_per_height = 0.9;
constexpr double count_tolerance = 0.02;
constexpr int max_passes = 5;

/// The rest skin meshed at one voxel size, if some grid offset gives one closed genus-0 piece
/// that keeps (nearly) all faces: a dropped piece bigger than a speck means a limb broke off.
std::optional<TriangleSoup> closed_skin(const HumanoidModel& model, double voxel_size) {
  const SignedDistanceFunction sdf = [&model](const Eigen::Vector3d& p) { return model.signed_distance(p); };
  const Eigen::Vector3d shifts[] = {{0.0, 0.0, 0.0}, {0.5, 0.5, 0.5}, {0.25, 0.75, 0.375}};
  for (const Eigen::Vector3d& shift : shifts) {
    LevelSetMeshingParameters parameters;
    parameters.voxel_size = voxel_size;
    parameters.grid_shift = shift;
    const TriangleSoup raw = mesh_level_set(sdf, model.bounds(), parameters);
    TriangleSoup skin = largest_component(raw);
    const ManifoldReport report = check_closed_manifold(skin);
    if (report.is_closed_manifold() && report.genus() == 0 && skin.F.rows() >= 0.99 * raw.F.rows()) return skin;
  }
  return std::nullopt;
}

}  // namespace

RestMesh mesh_rest_pose(const HumanoidModel& model, int target_vertices) {
  if (target_vertices < min_target_vertices || target_vertices > max_target_vertices)
    throw OptionError("target vertex count must be between " + std::to_string(min_target_vertices) + " and " +
                      std::to_string(max_target_vertices) + ", not " + std::to_string(target_vertices));
  double voxel_size = model.height * std::sqrt(vertices_per_squared_voxels_per_height / target_vertices);
  RestMesh best;
  double best_error = std::numeric_limits<double>::infinity();
  int pass = 1;
  for (; pass <= max_passes; ++pass) {
    std::optional<TriangleSoup> skin = closed_skin(model, voxel_size);
    if (!skin) {
      voxel_size *= 0.9;  // a finer grid resolves what broke (a thin wrist, a near-touching gap)
      continue;
    }
    const double count = static_cast<double>(skin->V.rows());
    const double error = std::abs(count - target_vertices) / target_vertices;
    if (error < best_error) {
      best_error = error;
      best = {std::move(*skin), voxel_size, 0};
    }
    if (error <= count_tolerance) break;
    voxel_size *= std::sqrt(count / target_vertices);  // count ~ 1 / voxel^2
  }
  best.meshing_passes = std::min(pass, max_passes);
  if (best.mesh.F.rows() == 0)
    throw NumericalError("the " + model.body + " humanoid gave no closed genus-0 skin for " +
                         std::to_string(target_vertices) + " vertices");
  return best;
}

}  // namespace seqsim
