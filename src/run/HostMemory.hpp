// keepFreedHostMemory: large host buffers freed by the time loop stay with the process.
#pragma once

namespace pcisph {

/// The time loop allocates and frees the same large host buffers over and over: the copies
/// from the device for the function objects and the writes, the cell grids of sampling.
/// glibc hands blocks above its mmap threshold (128 KiB at first) back to the system when
/// they are freed and trims the heap's top, so each new buffer starts on fresh pages, and
/// faulting those in cost more than the sampling itself (a 2D surge front of 62,500
/// particles: 21 ms a row, 7 ms with the memory kept). This keeps blocks up to 32 MiB in
/// the heap and the heap untrimmed below 1 GiB. No effect outside glibc.
void keepFreedHostMemory();

} // namespace pcisph
