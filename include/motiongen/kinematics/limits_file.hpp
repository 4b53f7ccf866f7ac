// Acceleration limits from a side file (URDF has no acceleration limits).
//
// Format: UTF-8 text; '#' starts a comment to the end of the line; blank lines are ignored; every
// other line is `<joint_name> <max_acceleration>` in rad/s² (m/s² for prismatic joints),
// separated by white space. Unknown joints, duplicates, non-positive or unparsable values are
// errors naming the file and line.
#pragma once

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "motiongen/kinematics/model_builder.hpp"

namespace motiongen::kinematics {

template <class S>
void apply_acceleration_limits_file(ModelBuilder<S>& builder, const Model<S>& model, const std::filesystem::path& path) {
  std::ifstream in(path);
  check(static_cast<bool>(in), "cannot open acceleration limits file '", path.string(), "'");
  std::string line;
  std::set<std::string> seen;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream s(line);
    std::string name, value_text, extra;
    if (!(s >> name)) continue;
    const std::string where = path.string() + ":" + std::to_string(line_no);
    check(static_cast<bool>(s >> value_text), where, ": joint '", name, "' has no acceleration value");
    check(!(s >> extra), where, ": unexpected '", extra, "' after the value of joint '", name, "'");
    std::size_t used = 0;
    double value = 0;
    try {
      value = std::stod(value_text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    check(used == value_text.size(), where, ": acceleration of joint '", name, "' is not a number: '", value_text, "'");
    check(value > 0 && std::isfinite(value), where, ": acceleration of joint '", name, "' must be positive, got ", value);
    check(seen.insert(name).second, where, ": joint '", name, "' is listed twice");
    check(model.has_joint(name), where, ": model '", model.name(), "' has no joint '", name, "'");
    builder.set_acceleration_limit(name, static_cast<S>(value));
  }
}

/// A copy of `model` with the acceleration limits of the side file at `path`.
template <class S>
Model<S> with_acceleration_limits(const Model<S>& model, const std::filesystem::path& path) {
  ModelBuilder<S> builder(model);
  apply_acceleration_limits_file(builder, model, path);
  return builder.build();
}

}  // namespace motiongen::kinematics
