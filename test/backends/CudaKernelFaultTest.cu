// A kernel that faults is reported with the phase of the step that ran it: with
// PCISPH_CUDA_CHECK=1 every phase synchronises, so the fault surfaces in its own phase's
// check (CudaBackend::checkPhase, a DeviceError naming it), not at some later copy. The fault is planted by this
// test (a write through a null pointer); it spoils the CUDA context, so this executable
// holds nothing else. Skipped (exit 77) without a CUDA device.
#define BOOST_TEST_MODULE cudaKernelFault
#include <boost/test/unit_test.hpp>

#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>

#include "RequireCudaDevice.cuh"
#include "backends/cuda/CudaBackend.cuh"

namespace {

__global__ void writeThroughNull(int* p) { p[threadIdx.x] = 1; }

} // namespace

BOOST_TEST_GLOBAL_FIXTURE(RequireCudaDevice);

BOOST_AUTO_TEST_CASE(aFaultingKernelIsNamedByItsPhase)
{
    setenv("PCISPH_CUDA_CHECK", "1", 1);
    pcisph::CudaBackend::checkPhase("hash+sort"); // a clean phase passes
    writeThroughNull<<<1, 32>>>(nullptr);
    std::string what, phase;
    try {
        pcisph::CudaBackend::checkPhase("pressure iterations");
    } catch (const pcisph::DeviceError& e) {
        what = e.what();
        phase = e.phase();
    }
    BOOST_TEST_MESSAGE(what);
    BOOST_TEST(phase == "pressure iterations");
    BOOST_TEST(what.find("in the 'pressure iterations' phase: CUDA error") != std::string::npos);
    BOOST_TEST(what.find("illegal") != std::string::npos);
}
