// keepFreedHostMemory: large host buffers freed by the time loop stay with the process.
#pragma once

namespace pcisph {

/// The time loop allocates and frees the same large host buffers over and over: the copies
/// from the device for the function objects and the writes, the cell grids of sampling.
/// glibc hands blocks above its mmap threshold (128 KiB at first) back to the system when
/// they are freed and trims the heap's top, so each new buffer starts on fresh pages, and
/// faulting those in can cost more than the sampling itself. This keeps blocks up to 32 MiB in
/// the heap and the heap untrimmed below 1 GiB. No effect outside glibc.
void keepFreedHostMemory();

} // namespace pcisph
