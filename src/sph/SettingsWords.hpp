// The words of system/sphSchemes and system/sphSolution that choose a method, as enums:
// read once (readSphSettings), compared as enums everywhere after. Each has nameOf(), the
// word as the dictionaries spell it (for logs, banners and error messages). Usable on the
// host and, as plain enums, in device code.
#pragma once

#include <initializer_list>
#include <string>

#include "sph/kernels/SmoothingKernel.hpp"

namespace pcisph {

/// system/sphSolution `solver`.
enum class SolverMethod {
    PCISPH, ///< prediction-correction (Solenthaler & Pajarola 2009)
    WCSPH   ///< weakly compressible, Tait's equation of state
};

/// system/sphSchemes `viscosity`.
enum class ViscosityModel : int {
    none = 0,
    laminar = 1,   ///< Morris et al. (1997)
    artificial = 2 ///< Monaghan (1992)
};

/// system/sphSchemes `massCalibration`.
enum class MassCalibration {
    lattice, ///< m = rho0 / sum_j W_ij: an interior lattice particle has rho0
    volume   ///< m = rho0 dp^D
};

/// system/sphSchemes `pressureGradient`.
enum class PressureGradient {
    kernel,        ///< the kernel's gradient (paper eq. 1)
    ThomasCouchman ///< its magnitude held at its peak inside the peak's radius
};

/// system/sphSchemes `boundary { slip ...; }`: how the viscous term treats the static
/// boundary particles.
enum class WallSlip {
    noSlip,  ///< the wall is at rest in the viscous term, as fluid at rest (the paper)
    freeSlip ///< no viscous force between fluid and wall particles: the wall holds only by pressure
};

/// system/sphSchemes `boundary { pressure ...; }`: where a boundary particle's pressure
/// comes from.
enum class WallPressure {
    density,     ///< its own density error, through the same update as the fluid (the paper, §5.4)
    extrapolated ///< the fluid's around it, plus the hydrostatic difference (Adami et al. 2012)
};

inline const char* nameOf(SolverMethod m) { return m == SolverMethod::PCISPH ? "PCISPH" : "WCSPH"; }

inline const char* nameOf(ViscosityModel m)
{
    switch (m) {
    case ViscosityModel::none: return "none";
    case ViscosityModel::laminar: return "laminar";
    case ViscosityModel::artificial: return "artificial";
    }
    return "?";
}

inline const char* nameOf(WallSlip w) { return w == WallSlip::noSlip ? "noSlip" : "freeSlip"; }

inline const char* nameOf(WallPressure w) { return w == WallPressure::density ? "density" : "extrapolated"; }

inline const char* nameOf(MassCalibration m) { return m == MassCalibration::lattice ? "lattice" : "volume"; }

inline const char* nameOf(PressureGradient g) { return g == PressureGradient::kernel ? "kernel" : "ThomasCouchman"; }

inline std::string nameOf(KernelType t) { return kernelTypeName(t); }

/// The value among `values` whose name is `word`; `fallback` when none is.
template <class E> E fromName(const std::string& word, std::initializer_list<E> values, E fallback)
{
    for (E v : values)
        if (word == nameOf(v)) return v;
    return fallback;
}

} // namespace pcisph
