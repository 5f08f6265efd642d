// Metacell encoder: turns a VolumeSource into metacell records (dissertation §2.3.1, §4.2),
// streaming the volume one metacell layer at a time.
//
// Layer c holds the gx × gy metacells (a, b, c). Its records are built from the m + 1 slices
// [m·c, min(m·c + m, nz − 1)]; the last slice of a layer is the first of the next, and it is kept in
// memory, so every slice is read from the source exactly once, in increasing z. Records follow the
// layout of storage/metacell/metacell_grid.h (read them with storage/metacell/metacell_record.h);
// vertices of partial metacells beyond the volume repeat the nearest vertex inside it.
// The metacells of a layer are encoded in parallel with ParallelFor.
//
// Memory: (m + 1) slices plus the records of one layer (gx·gy·RecordBytes), independent of nz.
// Ownership: the caller owns the source, the progress and the callback; the `records` buffer handed
// to the callback is only valid during that call.
// Thread safety: ForEachMetacellLayer is reentrant for distinct sources; the callback is called
// from the calling thread only, once per layer, in increasing layer order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>

#include "voxstore/progress.h"
#include "voxstore/status.h"
#include "storage/metacell/metacell_grid.h"
#include "voxstore/volume_source.h"

namespace voxstore {

struct MetacellEncodeOptions {
  int threads = 0;  // encoding threads per layer; 0 = all hardware threads
};

// Called once per layer with the layer's gx·gy records, in ID order (record r of the buffer is
// metacell ID layer·gx·gy + r), constant metacells included (IsConstantRecord() tells them apart).
// `records` holds count · grid.RecordBytes(type) bytes. A non-OK Status stops the encoding and is
// returned by ForEachMetacellLayer.
using MetacellLayerFn = std::function<Status(int64_t layer, const char* records, size_t count)>;

// Encodes every metacell of `source` cut by `grid`, calling `fn` for each of the grid.counts().z
// layers. `progress` (may be null) gets Start(total volume bytes) once and Advance(bytes read) per
// layer; when it reports Cancelled() between layers the encoding stops with Status::Cancelled.
// Errors: grid dims differ from the source's, invalid grid (MetacellGrid::Validate), a read error
// of the source, a NaN sample in a float32 volume (its position is named), or fn's own Status.
Status ForEachMetacellLayer(VolumeSource* source, const MetacellGrid& grid, Progress* progress,
                            const MetacellLayerFn& fn, const MetacellEncodeOptions& options = {});

}  // namespace voxstore
