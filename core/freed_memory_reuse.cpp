// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/freed_memory_reuse.h"

#include <cstdlib>  // defines __GLIBC__ under glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace phenoarm::core {

void keepFreedMemoryForReuse() {
#if defined(__GLIBC__)
  // Buffers up to 64 MB come from the heap, and up to 256 MB of freed heap stays mapped.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

}  // namespace phenoarm::core
