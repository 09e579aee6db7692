// keepFreedHostMemory: a large block freed and allocated again comes from the heap, not
// from fresh pages of the system.
#define BOOST_TEST_MODULE run_HostMemory
#include <boost/test/unit_test.hpp>

#include <cstdlib>
#include <cstring>

#include "run/HostMemory.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

using namespace pcisph;

BOOST_AUTO_TEST_CASE(large_blocks_stay_in_the_heap)
{
#if defined(__GLIBC__)
    const std::size_t bytes = std::size_t(16) << 20; // a million-particle float array, and more
    auto mapped = [] { return mallinfo2().hblkhd; }; // bytes in blocks of their own mapping
    // glibc's default would map a block this large on its own and unmap it when freed
    // (and after that, raise its threshold: so nothing this large is freed before the call).
    keepFreedHostMemory();
    void* a = std::malloc(bytes);
    BOOST_REQUIRE(a);
    std::memset(a, 1, bytes);
    BOOST_TEST(mapped() < bytes); // from the heap
    std::free(a);
    const std::size_t kept = mallinfo2().fordblks; // free bytes the heap keeps
    BOOST_TEST(kept >= bytes);                     // not trimmed back to the system
    void* b = std::malloc(bytes);
    BOOST_REQUIRE(b);
    std::memset(b, 2, bytes);
    BOOST_TEST(mapped() < bytes);
    std::free(b);
#else
    keepFreedHostMemory(); // no policy to check outside glibc
    BOOST_TEST_MESSAGE("not glibc: nothing to check");
#endif
}
