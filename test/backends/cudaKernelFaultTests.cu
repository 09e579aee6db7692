// A kernel that faults is reported with the phase of the step that ran it: with
// PCISPH_CUDA_CHECK=1 every phase synchronises, so the fault surfaces in its own phase's
// check (CudaBackend::checkPhase), not at some later copy. The fault is planted by this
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
    std::string what;
    try
    {
        pcisph::CudaBackend::checkPhase("pressure iterations");
    }
    catch (const std::runtime_error& e)
    {
        what = e.what();
    }
    BOOST_TEST_MESSAGE(what);
    BOOST_TEST(what.find("CUDA error in the 'pressure iterations' kernels") != std::string::npos);
    BOOST_TEST(what.find("illegal") != std::string::npos);
}
