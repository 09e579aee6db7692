// The backend contract (backends/BackendContract.hpp): the CPU backend meets it, and a type
// that lacks one member, or has it with the wrong signature, is rejected by the trait. The
// checks are static_asserts: this program fails to compile when one of them fails; its
// test cases repeat them at run time so that the report lists them.
#define BOOST_TEST_MODULE backendContract
#include <boost/test/unit_test.hpp>

#include "backends/BackendContract.hpp"
#include "backends/omp/OmpBackend.hpp"

using namespace pcisph;

namespace {

/// OmpBackend with one member replaced by one that lacks part of the contract or does not
/// take its arguments.
struct WithoutAsyncMax : OmpBackend
{
    struct AsyncMax // no value()
    {
        void start(const float*, int) {}
    };
};
struct WithoutSortPairs : OmpBackend
{
    static void sortPairs() {}
};
struct WithoutCheckPhase : OmpBackend
{
    static void checkPhase(int, int) {}
};
struct WithAnEventThatCannotWait : OmpBackend
{
    struct Event
    {
        void record() {}
    };
};
struct WithoutForEachParticleWithMax : OmpBackend
{
    template <class F> static void forEachParticleWithMax(int, int, F) {}
};
struct WithADescriptionThatIsNotText : OmpBackend
{
    static int description() { return 0; }
};
/// Nothing at all.
struct NotABackend
{
};

/// Lanes without sum(Real4).
struct LanesWithoutVectorSum
{
    static constexpr int size = 1;
    int rank() const { return 0; }
    float sum(float v) const { return v; }
};

static_assert(checkBackend<OmpBackend>());
static_assert(!isBackend<WithoutAsyncMax>);
static_assert(!backendContract::HasAsyncMax<WithoutAsyncMax>::value);
static_assert(!isBackend<WithoutSortPairs>);
static_assert(!backendContract::HasSortPairs<WithoutSortPairs>::value);
static_assert(!isBackend<WithoutCheckPhase>);
static_assert(!isBackend<WithAnEventThatCannotWait>);
static_assert(!backendContract::HasEvent<WithAnEventThatCannotWait>::value);
static_assert(!isBackend<WithoutForEachParticleWithMax>);
static_assert(!isBackend<WithADescriptionThatIsNotText>);
static_assert(!isBackend<NotABackend>);
static_assert(isLanes<SingleLane>);
static_assert(!isLanes<LanesWithoutVectorSum>);

} // namespace

BOOST_AUTO_TEST_CASE(theCpuBackendMeetsTheContract)
{
    BOOST_TEST(isBackend<OmpBackend>);
    BOOST_TEST(isLanes<SingleLane>);
}

BOOST_AUTO_TEST_CASE(aTypeLackingAMemberIsRejected)
{
    BOOST_TEST(!isBackend<WithoutAsyncMax>);
    BOOST_TEST(!isBackend<WithoutSortPairs>);
    BOOST_TEST(!isBackend<WithoutCheckPhase>);
    BOOST_TEST(!isBackend<WithAnEventThatCannotWait>);
    BOOST_TEST(!isBackend<WithoutForEachParticleWithMax>);
    BOOST_TEST(!isBackend<WithADescriptionThatIsNotText>);
    BOOST_TEST(!isBackend<NotABackend>);
    BOOST_TEST(!isLanes<LanesWithoutVectorSum>);
}
