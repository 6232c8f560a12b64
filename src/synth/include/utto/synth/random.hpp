#pragma once
// SynthRooms draws from the project's one generator (utto/core/random.hpp): a seed gives the same
// room and the same noise with every compiler and standard library.

#include "utto/core/random.hpp"

namespace utto::synth {

using utto::core::BitsToUnit;
using utto::core::HashCombine;
using utto::core::Mix64;
using utto::core::NormalFromKey;
using utto::core::Rng;

}  // namespace utto::synth
