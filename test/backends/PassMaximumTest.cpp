// Backend::forEachParticleWithMax and AsyncMax on the CPU backend (PassMaximumTestBody.hpp).
#define BOOST_TEST_MODULE passMaximumCpu
#include <boost/test/unit_test.hpp>

#include "backends/omp/OmpBackend.hpp"

using TestBackend = pcisph::OmpBackend;
#include "PassMaximumTestBody.hpp"
