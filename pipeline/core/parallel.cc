// Thread-count resolution for ParallelFor (see parallel.h).
#include "core/parallel.h"

#include <thread>

namespace aeroid {

int ResolveThreadCount(int requested) {
  if (requested > 0) return requested;
  unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

}  // namespace aeroid
