#include "run/HostMemory.hpp"

#include <cstdlib> // defines __GLIBC__ with glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace pcisph {

void keepFreedHostMemory()
{
#if defined(__GLIBC__)
    mallopt(M_MMAP_THRESHOLD, 32 << 20); // glibc's largest on 64-bit systems
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

} // namespace pcisph
