// SPDX-License-Identifier: MIT
// The named state spaces a policy can be learnt in (felis train --mode NAME): each name, what
// it is, and the space itself, in one list, so --help, the errors and the trainer read the same
// names. A table carries its own space in its header (qtable.hpp), so flying a table never
// needs this list; a new space is added here (CONTRIBUTING.md, "A new state space or state
// feature").
#pragma once

#include <string>
#include <vector>

#include "felis/fw/state.hpp"

namespace felis::sim {

struct NamedStateSpace {
  const char* name;     // "paper", "extended"
  const char* summary;  // one line, for help texts
  fw::StateSpace (*make)();
};

// Every named space, paper first.
const std::vector<NamedStateSpace>& StateSpaces();
std::vector<std::string> StateSpaceNames();
// The space of that name. Throws std::invalid_argument naming the known names otherwise.
fw::StateSpace StateSpaceByName(const std::string& name);

// The extended state (the paper's future work: the joint state makes it closer to Markov):
// psi 16 bins (wrapping), psi again in 8 bins over [-22.5, 22.5) deg (clamped: near upright,
// where the landing's roll error is decided, 5.625 deg bins instead of 22.5), the sign of theta
// (2 clamped bins split at 0: a drop's pitch stays near its start, docs/design.md), each joint
// angle 5 bins centred on the action levels. 6400 indices x 25 actions; 22 of the 128 psi bin
// pairs can occur (14 coarse bins, and the two at upright split in four), so 1100 of the states.
fw::StateSpace ExtendedStateSpace();

}  // namespace felis::sim
