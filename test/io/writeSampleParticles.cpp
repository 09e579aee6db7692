// Writes a known particles.vtu for the meshio test: N particles (default 7), deflated on
// T threads (default 1); with "time", also prints the seconds taken to write and to read
// them back.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "io/ParticleFile.hpp"

using namespace pcisph;

int main(int argc, char** argv)
{
    if (argc < 2 || argc > 5) {
        std::cerr << "usage: writeSampleParticles FILE [N [T [time]]]\n"
                     "  writes N (default 7) particles with known values, compressed on T threads\n"
                     "  (default 1); with time, prints the seconds taken to write and read them\n";
        return 1;
    }
    const long n = argc > 2 ? std::atol(argv[2]) : 7;
    const int threads = argc > 3 ? std::atoi(argv[3]) : 1;
    const bool timed = argc > 4 && std::strcmp(argv[4], "time") == 0;
    ParticleSet s;
    s.time = 0.25;
    s.dp = 0.01;
    s.h = 0.0115;
    s.dimension = 3;
    s.reserve(std::size_t(n));
    // Particle i: position (i, 2i, -i)/8, velocity (0.5i, -0.25, 1), p = 100 i, rho = 1000 + i,
    // type i % 2, id 10^10 + i (beyond Int32).
    for (long i = 0; i < n; ++i)
        s.push_back({i / 8.0, 2 * i / 8.0, -i / 8.0}, {0.5 * double(i), -0.25, 1}, 100.0f * float(i),
                    1000.0f + float(i), i % 2 ? ParticleType::boundary : ParticleType::fluid, 10000000000LL + i);
    try {
        if (!timed) {
            writeParticles(argv[1], s, threads);
            return 0;
        }
        // Three rounds: the first pays for the process's first touch of its memory.
        for (int round = 0; round < 3; ++round) {
            const auto t0 = std::chrono::steady_clock::now();
            writeParticles(argv[1], s, threads);
            const auto t1 = std::chrono::steady_clock::now();
            const ParticleSet back = readParticles(argv[1]);
            const auto t2 = std::chrono::steady_clock::now();
            std::cout << n << " particles: write " << std::chrono::duration<double>(t1 - t0).count() << " s, read "
                      << std::chrono::duration<double>(t2 - t1).count() << " s\n";
            if (back.size() != s.size() || back.id.back() != s.id.back()) return 2;
        }
    } catch (const std::exception& e) {
        std::cerr << e.what() << '\n';
        return 1;
    }
    return 0;
}
