#pragma once
// An XDMF description of a run file, so that ParaView (and any XDMF reader)
// opens the bodies and the mill parts over time. The .xmf holds only the
// structure and hyperslab selections; every number stays in the HDF5 file.
// Layout and limits: docs/output-format.md, Opening a run in ParaView.
#include <cstddef>
#include <string>

namespace millsim::io {

// RUN.h5 -> RUN.xmf (any other name: NAME.xmf appended).
std::string default_xdmf_path(const std::string& run_path);

// Writes `xmf_path` under a temporary name and renames it when complete. The
// data paths inside are relative to the .xmf's folder, so the pair can move
// together. One frame per `every` charge samples (output samples without the
// charge). Throws InputError (naming the file) if the run lacks what is needed.
void write_xdmf(const std::string& run_path, const std::string& xmf_path, std::size_t every = 1);

// The `every` that keeps an .xmf within `max_frames` frames (millsim run's own .xmf).
std::size_t xdmf_every_for(const std::string& run_path, std::size_t max_frames);

}  // namespace millsim::io
