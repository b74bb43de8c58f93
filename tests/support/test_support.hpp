// Shared helpers of the doctest suites.
#pragma once

#include <cstdint>
#include <string>

namespace handplan::test {

// Randomized sweeps take their case count and seed from the command line
// (--sweep-count=N --sweep-seed=S, before or among doctest's own options) or
// from HANDPLAN_SWEEP_COUNT / HANDPLAN_SWEEP_SEED; `fallback` otherwise.
int sweep_count(int fallback);
std::uint64_t sweep_seed(std::uint64_t fallback = 1);

// Paths: the source tree, and the read-only reference data beside it
// (../shared); shared_dir() is empty when that data is not there.
std::string source_dir();
std::string shared_dir();
std::string binary_dir();

}  // namespace handplan::test
