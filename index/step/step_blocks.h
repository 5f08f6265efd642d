// The renderer's files of a time step (dissertation §5.3.2; storage/blocks/, index/spatial/): the
// block files of 4³ and 8³ cells and their spatial index files (BONO tree + per-block octrees).
//
// WriteStepBlockFiles() writes them into a step directory; the ingest calls it before the step is
// published (index/step/time_step_ingest.h). AddStepBlocks() gives an already published step of a
// plain store its block files (`voxstore ingest --store S --timestep T --blocks --input V`), for a
// step ingested with --no-blocks. The bricks hold only the non-constant metacells, so the step's
// own data cannot give the blocks back; the input volume is read again instead, after checking that
// it is the step's volume: same grid, type and spacing, and its metacell intervals build the same
// compact interval tree as the step's index (byte for byte).
// The new files are written and synced in a scratch directory inside the step's ("new-blocks.tmp",
// owned by this process like an in-progress step directory: storage/store/writer_directory.h; a
// second process adding blocks to the step meanwhile is refused with one line),
// renamed into place (each spatial index file before its block file, which is what a renderer looks
// for), and then the step's catalog entry gains their sizes. The step's bricks and index are never
// touched; a failed or killed command leaves the step queryable and renderable as before (at worst
// with some complete new files in place, or a scratch directory after a kill; a rerun replaces
// both). Running it again on a complete step changes nothing.
// Thread safety: may run beside other writers of the store (storage/store/catalog.h). The
// FileSystem, source and progress are not owned.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "storage/base/progress.h"
#include "storage/base/status.h"
#include "storage/file_system.h"
#include "storage/store/catalog.h"
#include "storage/volume_source.h"

namespace voxstore::index {

// Sizes of a step's block and spatial index files.
struct StepBlockFiles {
  uint64_t block_file_bytes = 0;          // both block files
  std::map<std::string, double> spatial;  // "bono_bytes_4", "octree_bytes_8", ... (Table 5.3)
};

// Writes the block files and spatial index files of `source` into `dir` (BlockFileName(b),
// SpatialIndexFileName(b) for b = 4 and 8) and syncs them.
Result<StepBlockFiles> WriteStepBlockFiles(FileSystem* fs, const std::string& dir, VolumeSource* source,
                                           Progress* progress);

// Puts the sizes into a step's figures (the `extra` entries an ingest with blocks records).
void RecordStepBlockFiles(const StepBlockFiles& files, TimeStepStats* stats);

struct AddBlocksResult {
  TimeStepEntry entry;  // the step as now published
  bool added = false;   // false: the step already had its block files (nothing was done)
  double seconds = 0;
};

// Adds the block files to `timestep` of the plain store `store_dir` from `source`, the volume the
// step was ingested from (see above). One-line errors: not a store, a partitioned store, no such
// step, an input of another grid/type/spacing or with other metacells than the step.
Result<AddBlocksResult> AddStepBlocks(FileSystem* fs, const std::string& store_dir, int64_t timestep,
                                      VolumeSource* source, int threads, Progress* progress);

}  // namespace voxstore::index
