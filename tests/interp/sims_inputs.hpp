// Test support: the Sims creature's input names in sim's CreatureDef::inputs() order, as a
// local stand-in (the interp tests do not link the simulator). tests/sim/test_sims_inputs.cpp
// checks it against sims_creature().inputs().
#pragma once

#include <string>
#include <vector>

namespace evo::test {

/// time, (pos x|y|z BODY) per body, then (angle AXIS JOINT) per DOF.
inline std::vector<std::string> sims_inputs() {
  std::vector<std::string> r{"time"};
  for (const char* body : {"root", "left-upper-arm", "left-forearm", "right-upper-arm", "right-forearm"})
    for (const char* axis : {"x", "y", "z"}) r.push_back(std::string("(pos ") + axis + " " + body + ")");
  for (const char* a : {"(angle z left-shoulder)", "(angle y left-shoulder)", "(angle y left-elbow)",
                        "(angle z right-shoulder)", "(angle y right-shoulder)", "(angle y right-elbow)"})
    r.push_back(a);
  return r;
}

}  // namespace evo::test
