#include "query/isosurface_query.h"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

#include "query/query_budget.h"
#include "storage/metacell/metacell_record.h"

namespace voxstore::query {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Records handed from the reader thread to the triangulating thread: views of the read buffers,
// which they keep alive until the batch is dropped (no copy).
struct Batch {
  std::vector<RecordView> views;
  size_t records = 0;
  size_t pinned_bytes = 0;  // of the buffers the views hold (each counted once)
};

// Batches from the reader thread to the triangulating thread. Bounded: the reader blocks while
// `capacity` batches wait. Either side may close it (end of data or failure).
class BatchQueue {
 public:
  explicit BatchQueue(size_t capacity) : capacity_(capacity) {}

  // False when the consumer gave up (the reader should stop).
  bool Push(Batch batch) {
    std::unique_lock<std::mutex> lock(mu_);
    not_full_.wait(lock, [&] { return batches_.size() < capacity_ || consumer_gone_; });
    if (consumer_gone_) return false;
    batches_.push_back(std::move(batch));
    not_empty_.notify_one();
    return true;
  }
  // Waits for a batch; false at the end of the data.
  bool Pop(Batch* batch) {
    std::unique_lock<std::mutex> lock(mu_);
    not_empty_.wait(lock, [&] { return !batches_.empty() || producer_done_; });
    if (batches_.empty()) return false;
    *batch = std::move(batches_.front());
    batches_.pop_front();
    not_full_.notify_one();
    return true;
  }
  void ProducerDone() {
    std::lock_guard<std::mutex> lock(mu_);
    producer_done_ = true;
    not_empty_.notify_all();
  }
  void ConsumerGone() {
    std::lock_guard<std::mutex> lock(mu_);
    consumer_gone_ = true;
    not_full_.notify_all();
  }

 private:
  const size_t capacity_;
  std::mutex mu_;
  std::condition_variable not_full_, not_empty_;
  std::deque<Batch> batches_;
  bool producer_done_ = false, consumer_gone_ = false;
};

// The reader thread's work: every range of the query, in file order, cut into batches.
Status ReadActiveRecords(const index::TimeStep& step, double iso, const QueryOptions& options,
                         BatchQueue* queue, QueryStats* stats) {
  const auto start = Clock::now();
  std::vector<index::BrickRange> ranges;
  step.tree.Query(iso, &ranges);
  stats->ranges = ranges.size();
  const size_t rb = step.bricks->record_bytes();
  const size_t batch_records = std::max<size_t>(1, options.batch_bytes / rb);
  // The first batches are smaller (1/16 of batch_bytes, doubling), so that triangulation starts
  // soon after the first reads even when the whole query is only a few batches.
  size_t limit = std::max<size_t>(1, batch_records / 16);
  Batch batch;
  Status stopped = Status::Cancelled("query stopped by its consumer");
  auto sink = [&](RecordView view) -> Status {
    stats->active_metacells += view.count;
    while (view.count > 0) {
      const size_t take = std::min(view.count, limit - batch.records);
      if (batch.views.empty() || batch.views.back().owner != view.owner)
        batch.pinned_bytes += view.owner_bytes;
      batch.views.push_back({view.records, take, view.owner, view.owner_bytes});
      batch.records += take;
      view.records += take * rb;
      view.count -= take;
      // A batch ends at its record limit, or once its views hold twice batch_bytes of buffers
      // (short prefixes pin whole read buffers).
      if (batch.records == limit || batch.pinned_bytes >= 2 * options.batch_bytes) {
        if (!queue->Push(std::move(batch))) return stopped;
        batch = Batch();
        limit = std::min(batch_records, 2 * limit);
      }
    }
    return Status::Ok();
  };
  const ScalarType type = step.type;
  auto below_iso = [&](const char* record) { return RecordInterval(record, type).vmin < iso; };
  std::vector<RecordRange> reads;
  reads.reserve(ranges.size());
  for (const index::BrickRange& r : ranges) reads.push_back({r.first_record, r.record_count, r.prefix_only, r.bounded});
  // One pipelined read over all ranges: requests stay in flight across range boundaries.
  BrickReadStats io;
  const Status read = step.bricks->ReadRangeViews(reads, below_iso, sink, &io).status();
  stats->bytes_read = io.bytes_read;
  stats->requests = io.requests;
  VOXSTORE_RETURN_IF_ERROR(read);
  if (batch.records > 0 && !queue->Push(std::move(batch))) return stopped;
  stats->retrieval_seconds = SecondsSince(start);
  return Status::Ok();
}

// Triangulates batches until the reader is done; finishes the sink only when every read succeeded
// (*read_status is final once Pop() reports the end: the reader sets it before ProducerDone()).
template <typename T>
Status Triangulate(const index::TimeStep& step, double iso, const QueryOptions& options, MeshSink* sink,
                   BatchQueue* queue, const Status* read_status, IsosurfaceStats* out) {
  IsosurfaceOptions iso_options;
  iso_options.normals = options.normals;
  iso_options.threads = options.threads;
  IsosurfaceExtractor<T> extractor(step.grid, iso, iso_options, sink);
  Batch batch;
  std::vector<RecordSpan> spans;
  Status status;
  while (status.ok() && queue->Pop(&batch)) {
    spans.clear();
    for (const RecordView& view : batch.views) spans.push_back({view.records, view.count});
    status = extractor.Add(spans);
    batch = Batch();  // lets go of the read buffers
  }
  queue->ConsumerGone();
  if (status.ok() && read_status->ok()) status = extractor.Finish();
  *out = extractor.stats();
  return status;
}

// The query with options.batch_bytes fitted to the budget; `start` is when the call began.
Status RunWithinBudget(const index::TimeStep& step, double iso, const QueryOptions& options, MeshSink* sink,
                       QueryStats* stats, Clock::time_point start) {
  BatchQueue queue(static_cast<size_t>(std::max(1, options.queue_batches)));
  Status read_status;
  std::thread reader([&] {
    read_status = ReadActiveRecords(step, iso, options, &queue, stats);
    queue.ProducerDone();
  });
  IsosurfaceStats iso_stats;
  Status status;
  if (options.triangulate) {
    status = VisitScalarType(step.type, [&]<typename T>() {
      return Triangulate<T>(step, iso, options, sink, &queue, &read_status, &iso_stats);
    });
  } else {
    Batch discarded;
    while (queue.Pop(&discarded)) discarded = Batch();
  }
  reader.join();
  // A read failure is the root cause when both failed (the consumer then just stopped).
  if (!read_status.ok() && read_status.code() != Status::Code::kCancelled) return read_status;
  VOXSTORE_RETURN_IF_ERROR(status);
  VOXSTORE_RETURN_IF_ERROR(read_status);

  stats->active_bytes = stats->active_metacells * step.bricks->record_bytes();
  stats->triangles = iso_stats.triangles;
  stats->vertices = iso_stats.vertices;
  stats->active_cells = iso_stats.active_cells;
  stats->output_seconds = iso_stats.output_seconds;
  stats->triangulation_seconds = std::max(0.0, iso_stats.seconds - iso_stats.output_seconds);
  stats->total_seconds = SecondsSince(start);
  return Status::Ok();
}

}  // namespace

Status RunIsosurfaceQuery(const index::TimeStep& step, double iso, const QueryOptions& options,
                          MeshSink* sink, QueryStats* stats) {
  const auto start = Clock::now();
  *stats = QueryStats();
  VOXSTORE_RETURN_IF_ERROR(ValidateIsovalue(iso, step.type));
  QueryOptions budgeted = options;
  VOXSTORE_ASSIGN_OR_RETURN(budgeted.batch_bytes, BatchBytesWithinBudget(options, step.bricks->options()));
  return RunWithinBudget(step, iso, budgeted, sink, stats, start);
}

}  // namespace voxstore::query
