#include "render/brick_block_source.h"

#include <algorithm>
#include <array>
#include <list>
#include <mutex>
#include <unordered_map>
#include <utility>
#include <vector>

#include "storage/metacell/metacell_record.h"

namespace voxstore::render {
namespace {

// Decoded metacells kept for the gathers of b != m (each metacell serves several blocks).
class MetacellValueCache {
 public:
  static constexpr size_t kCapacity = 256;
  using Values = std::shared_ptr<const std::vector<float>>;

  Values Find(uint32_t id) {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = map_.find(id);
    if (it == map_.end()) return nullptr;
    lru_.splice(lru_.begin(), lru_, it->second);
    return it->second->second;
  }
  void Insert(uint32_t id, Values values) {
    std::lock_guard<std::mutex> lock(mu_);
    if (map_.count(id)) return;
    lru_.emplace_front(id, std::move(values));
    map_[id] = lru_.begin();
    if (lru_.size() > kCapacity) {
      map_.erase(lru_.back().first);
      lru_.pop_back();
    }
  }

 private:
  std::mutex mu_;
  std::list<std::pair<uint32_t, Values>> lru_;
  std::unordered_map<uint32_t, std::list<std::pair<uint32_t, Values>>::iterator> map_;
};

class BrickBlockSource final : public BlockSource {
 public:
  BrickBlockSource(std::shared_ptr<const index::StepMetacells> step, int b)
      : step_(std::move(step)), grid_(step_->info.dims, b), m_(step_->grid.m()) {}

  const BlockGrid& grid() const override { return grid_; }
  ScalarType type() const override { return step_->info.type; }
  size_t StoredBlockBytes() const override { return step_->grid.RecordBytes(type()); }
  std::optional<uint64_t> BytesReadFromFiles() const override { return step_->bytes_read(); }

  index::ValueRange range(uint32_t id) const override {
    if (grid_.b() == m_) return step_->range(id);
    if (grid_.b() < m_) {
      // A sub-block of one metacell: its exact range is in the metacell map.
      const auto o = grid_.Origin(id);
      const int n = m_ / grid_.b();
      int sub[3];
      for (int a = 0; a < 3; ++a) sub[a] = static_cast<int>(o[a] % m_) / grid_.b();
      const uint32_t mc = step_->grid.Id(o[0] / m_, o[1] / m_, o[2] / m_);
      return step_->SubBlockRange(mc, index::FirstSubBlock(m_, grid_.b()) + sub[0] + n * (sub[1] + n * sub[2]));
    }
    index::ValueRange r;
    ForEachMetacell(id, [&](uint32_t mc) { r.Extend(step_->range(mc)); });
    return r;
  }

  std::optional<std::vector<index::ValueRange>> RecordedGradientRanges() const override {
    // A block of b < m cells lies inside one metacell whose range is only a bound of its own.
    if (step_->gradient_ranges.empty() || grid_.b() < m_) return std::nullopt;
    if (grid_.b() == m_) return step_->gradient_ranges;
    std::vector<index::ValueRange> ranges(static_cast<size_t>(grid_.total()));
    for (uint32_t id = 0; id < ranges.size(); ++id) {
      ForEachMetacell(id, [&](uint32_t mc) { ranges[id].Extend(step_->gradient_ranges[mc]); });
    }
    return ranges;
  }

  Status ReadBlock(uint32_t id, float* out) const override {
    if (grid_.b() == m_) return ReadMetacell(id, out);
    return GatherBlock(id, out);
  }

  Status ReadBlocks(std::span<const uint32_t> ids, const BlockSink& sink) const override {
    if (grid_.b() != m_) return BlockSource::ReadBlocks(ids, sink);
    std::vector<float> values(step_->grid.ValueCount());
    return step_->ReadMetacells(ids, [&](uint32_t id, const char* record) {
      Decode(id, record, values.data());
      return sink(id, values.data());
    });
  }

 private:
  // Metacell id's (m+1)³ samples from its record, or its value when it is constant (no record).
  void Decode(uint32_t id, const char* record, float* out) const {
    const size_t count = step_->grid.ValueCount();
    if (record == nullptr) {
      std::fill(out, out + count, step_->range(id).vmin);
      return;
    }
    VisitScalarType(type(), [&]<typename T>() {
      for (size_t i = 0; i < count; ++i) out[i] = static_cast<float>(RecordValue<T>(record, i));
    });
  }

  Status ReadMetacell(uint32_t id, float* out) const {
    return step_->ReadMetacell(id, [&](uint32_t, const char* record) {
      Decode(id, record, out);
      return Status::Ok();
    });
  }

  Result<MetacellValueCache::Values> CachedMetacell(uint32_t id) const {
    if (auto values = cache_.Find(id)) return values;
    auto values = std::make_shared<std::vector<float>>(step_->grid.ValueCount());
    VOXSTORE_RETURN_IF_ERROR(ReadMetacell(id, values->data()));
    cache_.Insert(id, values);
    return MetacellValueCache::Values(std::move(values));
  }

  // Per axis, for each vertex i in [0, b] of a block at `origin`: the metacell coordinate and the
  // vertex inside it. A vertex on a metacell face is taken from the metacell that holds the block's
  // first vertex along that axis when it can be, so a block of b <= m reads one metacell.
  struct AxisMap {
    std::array<int64_t, 9> metacell{};
    std::array<int, 9> local{};
  };
  AxisMap MapAxis(int64_t origin, int64_t n) const {
    AxisMap a;
    for (int i = 0; i <= grid_.b(); ++i) {
      const int64_t v = std::min<int64_t>(origin + i, n - 1);
      const int64_t mc = v == origin ? origin / m_ : (v - 1) / m_;
      a.metacell[i] = mc;
      a.local[i] = static_cast<int>(v - mc * m_);
    }
    return a;
  }

  template <typename Fn>
  void ForEachMetacell(uint32_t id, Fn&& fn) const {
    const auto o = grid_.Origin(id);
    const Dims& d = grid_.dims();
    const AxisMap ax = MapAxis(o[0], d.x), ay = MapAxis(o[1], d.y), az = MapAxis(o[2], d.z);
    const int b = grid_.b();
    for (int64_t c = az.metacell[0]; c <= az.metacell[b]; ++c)
      for (int64_t bb = ay.metacell[0]; bb <= ay.metacell[b]; ++bb)
        for (int64_t a = ax.metacell[0]; a <= ax.metacell[b]; ++a) fn(step_->grid.Id(a, bb, c));
  }

  Status GatherBlock(uint32_t id, float* out) const {
    const auto o = grid_.Origin(id);
    const Dims& d = grid_.dims();
    const AxisMap ax = MapAxis(o[0], d.x), ay = MapAxis(o[1], d.y), az = MapAxis(o[2], d.z);
    const int side = grid_.side(), ms = m_ + 1;
    MetacellValueCache::Values values;
    uint32_t values_id = UINT32_MAX;
    for (int k = 0; k < side; ++k) {
      for (int j = 0; j < side; ++j) {
        for (int i = 0; i < side; ++i) {
          const uint32_t mc = step_->grid.Id(ax.metacell[i], ay.metacell[j], az.metacell[k]);
          if (mc != values_id) {
            VOXSTORE_ASSIGN_OR_RETURN(values, CachedMetacell(mc));
            values_id = mc;
          }
          *out++ = (*values)[static_cast<size_t>(ax.local[i] + ms * (ay.local[j] + ms * az.local[k]))];
        }
      }
    }
    return Status::Ok();
  }

  std::shared_ptr<const index::StepMetacells> step_;
  BlockGrid grid_;
  int m_;
  mutable MetacellValueCache cache_;
};

}  // namespace

std::unique_ptr<BlockSource> NewBrickBlockSource(std::shared_ptr<const index::StepMetacells> step, int b) {
  return std::make_unique<BrickBlockSource>(std::move(step), b);
}

}  // namespace voxstore::render
