#include "parallel.h"

#include <tbb/parallel_for.h>

namespace polyhex {

void parallel_blocks(long blocks, const std::function<void(long)>& body) {
  tbb::parallel_for(0L, blocks, [&](long b) { body(b); });
}

}  // namespace polyhex
