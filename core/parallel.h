#pragma once
// Blocks of work on the machine's threads (TBB, wrapped here only).
#include <functional>

namespace polyhex {

/// Runs body(b) for every b in [0, blocks), in parallel, and returns when all have run. The blocks
/// must not write to shared state; what each block computes cannot depend on the thread count.
void parallel_blocks(long blocks, const std::function<void(long)>& body);

}  // namespace polyhex
