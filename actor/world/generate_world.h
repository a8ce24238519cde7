// GenerateWorld: scenario + seed -> World (docs/design.md §3, docs/worlds.md; the thesis, §4.3 and
// appendix B).
//
// Pure and deterministic: the same scenario and seed give the same World, byte for byte, on every
// machine. What makes that hold: all randomness comes from qs::Rng (never std:: distributions or
// std::shuffle), sorting has total orders, sin/cos come from a fixed polynomial (YawDirection),
// and the generator's sources are compiled with -ffp-contract=off (actor/world/CMakeLists.txt).
//
// Each stage draws from its own stream, DeriveSeed(seed, k): floor plan (k = 1), boxes (2),
// start pose (3), targets (4). A stage's output depends on the earlier stages' geometry but not
// on how many numbers they drew, so e.g. changing n_targets never moves a box, and changing
// n_boxes leaves the floor plan as it was.
//
// Solids appear in this order: floor, ceiling, 4 outer walls, interior wall pieces, blockers,
// boxes.
#pragma once

#include <cstdint>
#include <string>

#include "actor/world/world.h"
#include "proto/env_config.pb.h"

namespace qs {

// Resolves and validates the scenario (ResolveScenario: ConfigError naming the field), then runs
// Algorithms 1-4. GenerationError, naming the scenario ("custom" without a preset) and the seed,
// when some stage cannot be satisfied.
World GenerateWorld(const ScenarioConfig& scenario, uint64_t seed);

// FNV-1a 64 over every field of the World in a fixed order (floats by their bit patterns, counts
// before sequences). Equal Worlds have equal digests; a golden digest in the tests catches any
// change that would alter worlds on some machine.
uint64_t WorldDigest(const World& world);

// One line for logs: scenario, seed, size, rooms, doorways (and how many blocked), boxes,
// targets, start pose and the digest.
std::string DescribeWorld(const World& world);

}  // namespace qs
