#include "seqsim/sequences/motion_file.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "seqsim/core/error.hpp"
#include "sequences/definition_lines.hpp"

namespace seqsim {
namespace {

constexpr double pi = 3.14159265358979323846;

// Variables every expression can read, at fixed slots; files add theirs after them.
enum BuiltInSlot : int {
  slot_t,
  slot_height,
  slot_pi,
  slot_leg_amplitude,
  slot_arm_amplitude,
  slot_phase_offset,
  slot_lean_degrees,
  slot_path_scale,
  slot_side,
  slot_phase,
  slot_p,
  built_in_slot_count
};

struct VariableInfo {
  const char* name;
  const char* meaning;
};
constexpr VariableInfo built_in_variable_info[] = {
    {"t", "normalised time of the frame, k / frames, in [0, 1)"},
    {"height", "body height in metres"},
    {"pi", "3.14159265358979323846"},
    {"leg_amplitude", "variation: scale of the leg swing, 1 for seed 0, in [0.9, 1.1]"},
    {"arm_amplitude", "variation: scale of the arm swing, 1 for seed 0, in [0.9, 1.1]"},
    {"phase_offset", "variation: gait phase at t = 0 in radians, 0 for seed 0, in [0, 2 pi)"},
    {"lean_degrees", "variation: added forward lean, 0 for seed 0, in [-2, 2]"},
    {"path_scale", "variation: scale of the root path, 1 for seed 0, in [0.9, 1.1]"},
    {"side", "1 for the left side, -1 for the right (limb channels and what uses it)"},
    {"phase", "gait phase, 2.0 * pi * cycles * t + phase_offset (after the cycles line)"},
    {"p", "the side's gait phase: phase on the left, phase + pi on the right (after the cycles line)"},
};
static_assert(std::size(built_in_variable_info) == built_in_slot_count);

// What a value depends on: time (t, phase, p) and the side (side, p, limb channels).
constexpr unsigned depends_on_time = 1, depends_on_side = 2;

enum class ChannelGroup { limb, global };
struct ChannelInfo {
  const char* name;
  ChannelGroup group;
};
// Limb channels first, in LimbAngles order; the global ones in MotionChannels order.
constexpr ChannelInfo channel_table[] = {
    {"hip_flexion", ChannelGroup::limb},    {"hip_abduction", ChannelGroup::limb},
    {"knee_flexion", ChannelGroup::limb},   {"ankle_dorsiflexion", ChannelGroup::limb},
    {"arm_swing", ChannelGroup::limb},      {"arm_abduction", ChannelGroup::limb},
    {"elbow_flexion", ChannelGroup::limb},  {"trunk_lean", ChannelGroup::global},
    {"pelvis_twist", ChannelGroup::global}, {"chest_twist", ChannelGroup::global},
    {"side_bend", ChannelGroup::global},    {"root_x", ChannelGroup::global},
    {"root_z", ChannelGroup::global},       {"lift", ChannelGroup::global},
};
constexpr int channel_count = static_cast<int>(std::size(channel_table));

double& channel_value(MotionChannels& c, int channel, int side) {
  LimbAngles& limb = c.limbs[static_cast<std::size_t>(side)];
  double* const fields[] = {&limb.hip_flexion,   &limb.hip_abduction,
                            &limb.knee_flexion,  &limb.ankle_dorsiflexion,
                            &limb.arm_swing,     &limb.arm_abduction,
                            &limb.elbow_flexion, &c.trunk_lean,
                            &c.pelvis_twist,     &c.chest_twist,
                            &c.side_bend,        &c.root_x,
                            &c.root_z,           &c.lift};
  return *fields[channel];
}

int find_channel(const std::string& name) {
  for (int k = 0; k < channel_count; ++k)
    if (name == channel_table[k].name) return k;
  return -1;
}

std::string channel_list() {
  std::string names;
  for (const ChannelInfo& channel : channel_table) names += std::string(channel.name) + ", ";
  return names + "pelvis, cycles";
}

/// Names a file may not define with let: they already mean something.
bool is_reserved(const std::string& name) {
  for (const char* keyword : {"let", "description", "pelvis", "cycles", "about_x", "about_y", "about_z"})
    if (name == keyword) return true;
  for (const std::string& function : expression_functions())
    if (name == function.substr(0, function.find('('))) return true;
  return find_channel(name) >= 0;
}

int rotation_axis(const std::string& name) {
  if (name == "about_x") return 0;
  if (name == "about_y") return 1;
  if (name == "about_z") return 2;
  return -1;
}

}  // namespace

MotionDefinition::MotionDefinition(const SequenceFile& file) : name_(file.name), path_(file.path) {
  using definition_files::Line;
  // The variables defined so far: built-ins, then the file's lets, cycles and channels in order.
  std::vector<std::string> names;
  for (const VariableInfo& info : built_in_variable_info) names.emplace_back(info.name);
  std::vector<unsigned> flags(names.size(), 0);  // what each name's value depends on
  flags[slot_t] = flags[slot_phase] = depends_on_time;
  flags[slot_side] = depends_on_side;
  flags[slot_p] = depends_on_time | depends_on_side;
  std::vector<std::size_t> defined_on(names.size(), 0);  // line of each name, 0 for built-ins
  std::vector<std::size_t> channel_line(channel_count, 0);
  std::size_t description_line = 0, cycles_line = 0, pelvis_line = 0;

  const auto fail = [&](const Line& line, const std::string& what) { definition_files::fail(path_, line, what); };
  const Expression::Lookup lookup = [&](std::string_view name, std::string& why) -> int {
    const bool gait = name == "phase" || name == "p";
    if (gait && cycles_line == 0) {
      why = std::string(name) + " is defined by a 'cycles = N' line before this one";
      return -1;
    }
    for (std::size_t k = 0; k < names.size(); ++k)
      if (names[k] == name) return static_cast<int>(k);
    return -1;
  };
  const auto parse = [&](const Line& text, unsigned& depends) {
    Expression expression = Expression::parse(text.text, lookup, {path_, text.number, text.column});
    depends = 0;
    for (const int slot : expression.variables()) depends |= flags[static_cast<std::size_t>(slot)];
    return expression;
  };
  const auto define = [&](const std::string& name, unsigned depends, std::size_t line) {
    names.push_back(name);
    flags.push_back(depends);
    defined_on.push_back(line);
    return static_cast<int>(names.size() - 1);
  };
  // "NAME = EXPRESSION": the expression part, after the '='.
  const auto after_equals = [&](const Line& line, std::size_t name_length, const std::string& what) {
    const Line rest = definition_files::rest_after(line, name_length);
    if (rest.text.empty() || rest.text.front() != '=') fail(rest, "expected '=' after " + what);
    const Line expression = definition_files::rest_after(rest, 1);
    if (expression.text.empty()) fail(expression, "expected an expression after '='");
    return expression;
  };

  for (const Line& line : definition_files::meaningful_lines(file.text)) {
    const std::string word = definition_files::leading_name(line);
    Statement statement;
    statement.line = line.number;
    if (word == "description") {
      definition_files::read_description(path_, line, description_, description_line);
      continue;
    }
    if (word == "let") {
      const Line rest = definition_files::rest_after(line, word.size());
      const std::string name = definition_files::leading_name(rest);
      if (name.empty()) fail(rest, "expected 'let NAME = EXPRESSION'");
      if (is_reserved(name)) fail(rest, "'" + name + "' is a channel, function or keyword; choose another name");
      const auto known = std::find(names.begin(), names.end(), name);
      if (known != names.end()) {
        const std::size_t first = defined_on[static_cast<std::size_t>(known - names.begin())];
        fail(rest, "'" + name + "' is " +
                       (first ? "already defined on line " + std::to_string(first) : "a built-in variable"));
      }
      unsigned depends = 0;
      statement.kind = Statement::Kind::let;
      statement.expression = parse(after_equals(rest, name.size(), "'let " + name + "'"), depends);
      statement.per_side = depends & depends_on_side;
      statement.slot = define(name, depends, line.number);
      statements_.push_back(std::move(statement));
      continue;
    }
    if (word.empty())
      fail(line,
           "expected 'CHANNEL = EXPRESSION', 'let NAME = EXPRESSION', 'pelvis = about_y(...) * ...' or "
           "'description TEXT'");
    if (word == "pelvis") {
      if (pelvis_line) fail(line, "pelvis is set twice (first on line " + std::to_string(pelvis_line) + ")");
      pelvis_line = line.number;
      Line rest = after_equals(line, word.size(), "'pelvis'");
      statement.kind = Statement::Kind::pelvis;
      // A product of about_x(E), about_y(E), about_z(E), in the order written.
      for (;;) {
        const std::string rotation = definition_files::leading_name(rest);
        const int axis = rotation_axis(rotation);
        if (axis < 0) fail(rest, "expected about_x(DEGREES), about_y(DEGREES) or about_z(DEGREES)");
        const Line open = definition_files::rest_after(rest, rotation.size());
        if (open.text.empty() || open.text.front() != '(') fail(open, "expected '(' after " + rotation);
        std::size_t depth = 0, close = 0;
        for (; close < open.text.size(); ++close) {
          if (open.text[close] == '(') ++depth;
          if (open.text[close] == ')' && --depth == 0) break;
        }
        if (close == open.text.size()) fail(open, "missing ')' after " + rotation + "(");
        const Line inner{line.number, open.column + 1, open.text.substr(1, close - 1)};
        if (inner.text.find_first_not_of(" \t") == std::string::npos) fail(inner, "expected an angle in degrees");
        unsigned depends = 0;
        Expression angle = parse(inner, depends);
        if (depends & depends_on_side)
          fail(inner, "the pelvis rotation depends on the side (through p, side or a limb channel)");
        statement.factors.emplace_back(axis, std::move(angle));
        rest = definition_files::rest_after(open, close + 1);
        if (rest.text.empty()) break;
        if (rest.text.front() != '*')
          fail(rest, "expected '*' between rotations, not '" + rest.text.substr(0, 1) + "'");
        rest = definition_files::rest_after(rest, 1);
      }
      statements_.push_back(std::move(statement));
      continue;
    }
    if (word == "cycles") {
      if (cycles_line) fail(line, "cycles is set twice (first on line " + std::to_string(cycles_line) + ")");
      unsigned depends = 0;
      statement.kind = Statement::Kind::cycles;
      statement.expression = parse(after_equals(line, word.size(), "'cycles'"), depends);
      if (depends & (depends_on_time | depends_on_side)) fail(line, "cycles must not depend on t or the side");
      statement.slot = define("cycles", depends, line.number);
      cycles_line = line.number;
      statements_.push_back(std::move(statement));
      continue;
    }
    const int channel = find_channel(word);
    if (channel < 0) {
      const auto known = std::find(names.begin(), names.end(), word);
      if (known != names.end() && known - names.begin() < built_in_slot_count)
        fail(line, "'" + word + "' is a built-in variable and cannot be set");
      fail(line, "unknown channel '" + word + "' (channels: " + channel_list() + "; variables are defined with 'let " +
                     word + " = ...')");
    }
    std::size_t& first = channel_line[static_cast<std::size_t>(channel)];
    if (first) fail(line, word + " is set twice (first on line " + std::to_string(first) + ")");
    first = line.number;
    unsigned depends = 0;
    statement.kind = Statement::Kind::channel;
    statement.channel = channel;
    statement.expression = parse(after_equals(line, word.size(), "'" + word + "'"), depends);
    if (channel_table[channel].group == ChannelGroup::limb) {
      statement.per_side = true;
      depends |= depends_on_side;  // a limb channel holds the side's value
    } else if (depends & depends_on_side) {
      fail(line, word + " depends on the side (through p, side or a limb channel); only the limb channels can");
    }
    statement.slot = define(word, depends, line.number);
    statements_.push_back(std::move(statement));
  }

  for (int channel = 0; channel < channel_count; ++channel)
    if (channel_table[channel].group == ChannelGroup::limb && channel_line[static_cast<std::size_t>(channel)] == 0)
      throw InputError(path_, 0,
                       std::string("missing required channel '") + channel_table[channel].name +
                           "' (every limb channel must be set: hip_flexion, hip_abduction, knee_flexion, "
                           "ankle_dorsiflexion, arm_swing, arm_abduction, elbow_flexion)");
  slot_count_ = names.size();
}

MotionChannels MotionDefinition::evaluate(double t, const MotionVariation& variation, double height) const {
  std::vector<double> values(slot_count_, 0.0);
  values[slot_t] = t;
  values[slot_height] = height;
  values[slot_pi] = pi;
  values[slot_leg_amplitude] = variation.leg_amplitude;
  values[slot_arm_amplitude] = variation.arm_amplitude;
  values[slot_phase_offset] = variation.phase;
  values[slot_lean_degrees] = variation.lean_degrees;
  values[slot_path_scale] = variation.path_scale;
  MotionChannels channels;
  for (int side = 0; side < 2; ++side) {
    values[slot_side] = side == 0 ? 1.0 : -1.0;
    if (side == 1) values[slot_p] = values[slot_phase] + pi;
    for (const Statement& statement : statements_) {
      if (side == 1 && !statement.per_side) continue;
      switch (statement.kind) {
        case Statement::Kind::let:
          values[static_cast<std::size_t>(statement.slot)] = statement.expression.evaluate(values.data());
          break;
        case Statement::Kind::cycles: {
          const double cycles = statement.expression.evaluate(values.data());
          values[static_cast<std::size_t>(statement.slot)] = cycles;
          values[slot_phase] = 2.0 * pi * cycles * t + variation.phase;
          values[slot_p] = values[slot_phase];
          break;
        }
        case Statement::Kind::channel: {
          const double value = statement.expression.evaluate(values.data());
          values[static_cast<std::size_t>(statement.slot)] = value;
          channel_value(channels, statement.channel, side) = value;
          if (!std::isfinite(value)) {
            std::ostringstream what;
            what << channel_table[statement.channel].name << " is " << value << " at t = " << t
                 << (statement.per_side ? side == 0 ? " (left)" : " (right)" : "");
            throw NumericalError(path_ + ":" + std::to_string(statement.line) + ": " + what.str());
          }
          break;
        }
        case Statement::Kind::pelvis:
          for (const auto& [axis, angle] : statement.factors) {
            const double degrees = angle.evaluate(values.data());
            if (!std::isfinite(degrees)) {
              std::ostringstream what;
              what << "a pelvis rotation is " << degrees << " degrees at t = " << t;
              throw NumericalError(path_ + ":" + std::to_string(statement.line) + ": " + what.str());
            }
            channels.pelvis.push_back({axis, degrees});
          }
          break;
      }
    }
  }
  return channels;
}

std::vector<std::string> MotionDefinition::channel_names() {
  std::vector<std::string> names;
  for (const ChannelInfo& channel : channel_table) names.emplace_back(channel.name);
  names.emplace_back("pelvis");
  names.emplace_back("cycles");
  return names;
}

std::vector<std::string> MotionDefinition::built_in_variables() {
  std::vector<std::string> lines;
  for (const VariableInfo& info : built_in_variable_info) lines.push_back(std::string(info.name) + ": " + info.meaning);
  return lines;
}

}  // namespace seqsim
