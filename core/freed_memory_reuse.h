// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

namespace phenoarm::core {

/// Keeps memory the pipeline frees in the process for its next plant instead of handing it
/// back to the system. A plant's clouds take a few megabytes each; with glibc's defaults such
/// buffers are mapped afresh and unmapped again, and every page is faulted in on first touch:
/// that made the thesis method's merge 3 ms instead of 0.3 ms per plant
/// (bench-pipeline --views 3). Call once at the start of main. Does nothing outside glibc.
void keepFreedMemoryForReuse();

}  // namespace phenoarm::core
