#include "renderer/gl/malloc_config.h"

#include <malloc.h>

#include <mutex>

namespace sfsat {

void ConfigureMallocForLlvmpipe() {
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    mallopt(M_TOP_PAD, 64 << 20);
  });
}

}  // namespace sfsat
