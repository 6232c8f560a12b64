#pragma once
// SynthRooms draws from the project's one generator (utto/core/random.hpp): a seed gives the same
// room and the same noise with every compiler and standard library.

#include "utto/core/random.hpp"

namespace utto::synth {

using utto::BitsToUnit;
using utto::HashCombine;
using utto::Mix64;
using utto::NormalFromKey;
using utto::Rng;

}  // namespace utto::synth
