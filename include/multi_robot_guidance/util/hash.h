#pragma once
// FNV-1a 64, the one hash behind every fingerprint the stack records (graphs, visibility,
// model and solver parameters, policy-file checksums, episode seeds): cheap, byte-order
// explicit where it matters, and stable across runs and machines.
#include <cstddef>
#include <cstdint>

namespace mrg {

constexpr uint64_t kFnvOffsetBasis = 0xcbf29ce484222325ULL;
// The seed that Graph::hash, ModelParams::hash and episodeSeed start from: the offset basis
// with its last decimal digit lost (1469598103934665603 instead of ...6037). It hashes as well;
// it stays so that the graph and model hashes in existing policy files and indexes, and the
// seeded Experiment-1 episodes, keep their values.
constexpr uint64_t kFnvRecordSeed = 1469598103934665603ULL;

// Continues the hash `seed` over `size` bytes.
uint64_t fnv1a64(const void* data, size_t size, uint64_t seed = kFnvOffsetBasis);
// Continues the hash over the 8 bytes of `value`, least significant first on any machine.
uint64_t fnv1a64Int(int64_t value, uint64_t seed);

}  // namespace mrg
