// Controller binding: checking a controller against a creature, trace channels.
#include "sim/binding.hpp"

#include <set>
#include <string>
#include <vector>

namespace evo::sim {

void check_controller(const CreatureDef& creature, const evo::Controller& c) { ControllerChecker(creature).check(c); }

ControllerChecker::ControllerChecker(const CreatureDef& creature)
    : creature_(creature.name), dofs_(creature.dof_names()) {
  slots_.inputs = creature.inputs();
}

void ControllerChecker::check(const evo::Controller& c) const {
  const std::vector<std::string>& want = dofs_;
  auto list = [](const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& n : v) s += (s.empty() ? "" : " ") + n;
    return s;
  };
  if (c.dofs != want) {
    // Name the first DOF that is wrong: unknown (a misspelling), missing, or out of order.
    const std::string head = "the controller does not fit creature '" + creature_ + "': ";
    const std::string tail = "; the creature's DOFs are (" + list(want) + "), the controller's (" + list(c.dofs) + ")";
    const std::set<std::string> wanted(want.begin(), want.end()), have(c.dofs.begin(), c.dofs.end());
    for (const std::string& d : c.dofs)
      if (!wanted.count(d)) throw evo::UsageError(head + "unknown DOF " + d + tail);
    std::vector<std::string> missing;
    for (const std::string& w : want)
      if (!have.count(w)) missing.push_back(w);
    if (!missing.empty())
      throw evo::UsageError(head + "missing DOF " + missing.front() +
                            (missing.size() > 1 ? " and " + std::to_string(missing.size() - 1) + " more" : std::string()) +
                            tail);
    for (size_t i = 0; i < c.dofs.size() && i < want.size(); ++i)
      if (c.dofs[i] != want[i])
        throw evo::UsageError(head + "DOF " + c.dofs[i] + " is out of order (expected " + want[i] + " there)" + tail);
    throw evo::UsageError(head + "a DOF is given twice" + tail);
  }
  if (c.genomes.size() != c.dofs.size())
    throw evo::UsageError("controller has " + std::to_string(c.genomes.size()) + " genomes for " +
                          std::to_string(c.dofs.size()) + " DOFs");
  for (size_t i = 0; i < c.genomes.size(); ++i) {
    try {
      c.genomes[i].validate(slots_);
    } catch (const evo::UsageError& e) {
      throw evo::UsageError("controller DOF '" + c.dofs[i] + "': " + e.what());
    }
  }
}

namespace detail {

std::vector<Channel> resolve_trace(const CreatureDef& c, const std::vector<std::string>& inputs,
                                   const std::vector<std::string>& names, bool simbicon) {
  static constexpr const char* kTorque[3] = {"torso", "swing-hip", "stance-hip"};
  static constexpr const char* kAxis[3] = {"x", "y", "z"};
  std::vector<Channel> out;
  out.reserve(names.size());
  for (const std::string& n : names) {
    bool found = false;
    for (size_t i = 0; i < inputs.size() && !found; ++i)
      if (inputs[i] == n) {
        out.push_back({ChannelKind::Input, static_cast<int>(i)});
        found = true;
      }
    for (size_t d = 0; d < c.dofs.size() && !found; ++d) {
      if (n == "(output " + c.dofs[d].name + ")") {
        out.push_back({ChannelKind::Output, static_cast<int>(d)});
        found = true;
      } else if (n == "(target " + c.dofs[d].name + ")") {
        out.push_back({ChannelKind::Target, static_cast<int>(d)});
        found = true;
      }
    }
    if (!found && n == "(up " + c.bodies.at(static_cast<size_t>(c.root)).name + ")") {
      out.push_back({ChannelKind::Up, 0});
      found = true;
    }
    if (!found && n == "(forward " + c.bodies.at(static_cast<size_t>(c.root)).name + ")") {
      out.push_back({ChannelKind::Forward, 0});
      found = true;
    }
    for (int k = 0; k < 9 && simbicon && !found; ++k)
      if (n == std::string("(torque ") + kTorque[k / 3] + " " + kAxis[k % 3] + ")") {
        out.push_back({ChannelKind::Torque, k});
        found = true;
      }
    if (!found)
      throw evo::UsageError("EpisodeDef::trace: unknown channel '" + n +
                            "' (an input name, (output DOF), (target DOF), (up ROOT), (forward ROOT), or under the "
                            "SIMBICON control mode (torque torso|swing-hip|stance-hip x|y|z))");
  }
  return out;
}

}  // namespace detail

}  // namespace evo::sim
