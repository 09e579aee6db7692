// The largest value of a pass (Backend::forEachParticleWithMax), written once for both
// backends: backends_PassMaximum_cpu includes it with OmpBackend, backends_PassMaximum_cuda
// with CudaBackend (there the maximum is reduced by the pass's own blocks, which reset what
// they reduce into for the next pass). The same rules hold for AsyncMax::start over an
// array (BackendContract.hpp): NaN when any value is NaN, values below zero as +0. TestBackend names the backend; the
// including file sets up the test module.
#pragma once

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <boost/test/unit_test.hpp>
#include <thrust/copy.h>

namespace passMaximum {

/// values[i] on the first lane of particle i, 0 on the others (as the PCISPH prediction
/// returns its error measure).
struct ValueOf
{
    const float* values;
    template <class Lanes> PCISPH_HD float operator()(int i, const Lanes& lanes) const
    {
        return lanes.rank() == 0 ? values[i] : 0.f;
    }
};

using Backend = TestBackend;

/// The largest of values[begin, end) as the backend's pass finds it.
inline float passMaximum(const std::vector<float>& values, int begin, int end, Backend::AsyncMax& largest)
{
    Backend::Vector<float> device(values.size());
    thrust::copy(values.begin(), values.end(), device.begin());
    Backend::forEachParticleWithMax(begin, end, ValueOf{thrust::raw_pointer_cast(device.data())}, largest);
    return largest.value();
}

inline std::vector<float> randomValues(int n, unsigned seed)
{
    std::mt19937 g(seed);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    std::vector<float> v(std::size_t(n), 0.f);
    for (float& x : v) x = u(g);
    return v;
}

BOOST_AUTO_TEST_CASE(theLargestValueOfTheRangeAndNoneOutsideIt)
{
    Backend::AsyncMax largest;
    // More particles than one block holds, a range that starts off a block's boundary,
    // larger values just outside it on both sides.
    std::vector<float> v = randomValues(100'003, 1);
    v[6] = 9.f;
    v[99'990] = 8.f;
    v[54'321] = 5.f;
    BOOST_TEST(passMaximum(v, 7, 99'990, largest) == 5.f);
    BOOST_TEST(passMaximum(v, 0, 100'003, largest) == 9.f);
}

BOOST_AUTO_TEST_CASE(eachPassReportsItsOwnMaximumNotTheLargestSoFar)
{
    Backend::AsyncMax largest;
    std::vector<float> v = randomValues(20'000, 2);
    v[123] = 7.f;
    BOOST_TEST(passMaximum(v, 0, 20'000, largest) == 7.f);
    v[123] = 0.25f;
    v[19'999] = 2.f;
    BOOST_TEST(passMaximum(v, 0, 20'000, largest) == 2.f);
    // One particle, in a grid of one block.
    BOOST_TEST(passMaximum(v, 123, 124, largest) == 0.25f);
}

BOOST_AUTO_TEST_CASE(anEmptyRangeOrZerosGiveZero)
{
    Backend::AsyncMax largest;
    std::vector<float> v(1000, 0.f);
    v[10] = -0.f;
    BOOST_TEST(passMaximum(v, 0, 1000, largest) == 0.f);
    BOOST_TEST(!std::signbit(largest.value()));
    v[500] = 3.f;
    BOOST_TEST(passMaximum(v, 500, 500, largest) == 0.f);
}

BOOST_AUTO_TEST_CASE(aValueThatIsNotANumberIsReportedAsSuch)
{
    // A step whose density error is NaN must not read as converged (NaN > eta is false;
    // so is NaN <= eta, which the solver's convergence test is).
    Backend::AsyncMax largest;
    std::vector<float> v = randomValues(5000, 3);
    v[4000] = std::numeric_limits<float>::quiet_NaN();
    BOOST_TEST(std::isnan(passMaximum(v, 0, 5000, largest)));
    BOOST_TEST(passMaximum(v, 0, 4000, largest) <= 1.f); // and the next pass is clean
}

/// The largest of values[0, n) as the backend's AsyncMax::start finds it.
inline float arrayMaximum(const std::vector<float>& values, int n, Backend::AsyncMax& largest)
{
    Backend::Vector<float> device(values.size());
    thrust::copy(values.begin(), values.end(), device.begin());
    largest.start(thrust::raw_pointer_cast(device.data()), n);
    return largest.value();
}

BOOST_AUTO_TEST_CASE(aPassCountsValuesBelowZeroAsZero)
{
    Backend::AsyncMax largest;
    std::vector<float> v(3000, -2.f);
    v[17] = -0.f;
    BOOST_TEST(passMaximum(v, 0, 3000, largest) == 0.f);
    BOOST_TEST(!std::signbit(largest.value()));
    v[2999] = 0.5f;
    BOOST_TEST(passMaximum(v, 0, 3000, largest) == 0.5f);
}

BOOST_AUTO_TEST_CASE(anArrayFollowsThePassRules)
{
    Backend::AsyncMax largest;
    std::vector<float> v = randomValues(50'001, 4);
    v[31'000] = 6.f;
    BOOST_TEST(arrayMaximum(v, 50'001, largest) == 6.f);
    BOOST_TEST(arrayMaximum(v, 31'000, largest) < 6.f); // each reduction its own maximum
    BOOST_TEST(arrayMaximum(v, 0, largest) == 0.f);     // an empty range
    std::vector<float> negative(2000, -1.f);
    negative[5] = -0.f;
    BOOST_TEST(arrayMaximum(negative, 2000, largest) == 0.f);
    BOOST_TEST(!std::signbit(largest.value()));
    // A NaN anywhere, first or last or between, is reported as such.
    for (const int at : {0, 777, 49'999, 50'000}) {
        std::vector<float> w = v;
        w[std::size_t(at)] = std::numeric_limits<float>::quiet_NaN();
        BOOST_TEST_INFO("NaN at " << at);
        BOOST_TEST(std::isnan(arrayMaximum(w, 50'001, largest)));
    }
    BOOST_TEST(arrayMaximum(v, 50'001, largest) == 6.f); // and the next one is clean
}

} // namespace passMaximum
