// The zlib compressor of the particle writer: VTK's vtkZLibDataCompressor format, each block
// deflated in chunks on several threads.
#pragma once

#include <vtkSmartPointer.h>
#include <vtkZLibDataCompressor.h>

namespace pcisph::io {

/// A compressor for vtkXMLWriter that writes exactly vtkZLibDataCompressor's format (and
/// names itself so in the file), deflating each block in chunks of at least 256 kB on up to
/// `threads` threads.
vtkSmartPointer<vtkZLibDataCompressor> makeParallelZLibCompressor(int threads);

/// Threads for a file's compression: `requested` when positive, else half the host's, 1 to
/// 8 (the other half for the solver's own threads and the other files being written).
int compressionThreadsFor(int requested);

} // namespace pcisph::io
