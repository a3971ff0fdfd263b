#include "xf/ecs/workers.hpp"

#include "xf/ecs/world.hpp"

namespace xf {

jobs::WorkerPool& install_workers(World& world, unsigned threads) {
  const unsigned count = threads == 0 ? 1u : threads;
  if (Workers* w = world.try_resource<Workers>(); w != nullptr && w->pool && w->pool->threads() == count)
    return *w->pool;
  return *world.set_resource<Workers>("workers", Workers{std::make_shared<jobs::WorkerPool>(count)}).pool;
}

jobs::WorkerPool* workers(World& world) {
  Workers* w = world.try_resource<Workers>();
  return w != nullptr ? w->pool.get() : nullptr;
}

}  // namespace xf
