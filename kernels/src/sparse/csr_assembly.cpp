#include "hexflow/kernels/sparse/csr_assembly.h"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_scan.h>

#include <algorithm>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"

namespace hexflow::kernels {

namespace {
using Range = oneapi::tbb::blocked_range<std::size_t>;

// Exclusive prefix sum of `v` into `out` (out.size() == v.size() + 1), in parallel (the final
// pass writes every entry after the first).
template <class In, class Out>
void exclusive_scan(const In& v, Out& out) {
  out.resize(v.size() + 1);
  out[0] = 0;
  oneapi::tbb::parallel_scan(
      Range(0, v.size(), kGrainCheap), std::size_t{0},
      [&](const Range& r, std::size_t sum, bool final) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          sum += v[i];
          if (final) out[i + 1] = sum;
        }
        return sum;
      },
      [](std::size_t a, std::size_t b) { return a + b; });
}

// Fixed number of blocks of the counting sort: it depends on nothing but the input, so the
// result is the same at any thread count.
constexpr std::size_t kBlocks = 16;
class SpanSource final : public TripletSource {
 public:
  explicit SpanSource(std::span<const Triplet> t) : t_(t) {}
  std::size_t num_items() const override { return t_.size(); }
  std::size_t count(std::size_t) const override { return 1; }
  void emit(std::size_t item, std::span<Triplet> out) const override { out[0] = t_[item]; }

 private:
  std::span<const Triplet> t_;
};
}  // namespace

CsrMatrix assemble_csr(index_t rows, index_t cols, const TripletSource& source) {
  // 1. Count per item, prefix-sum, fill: the triplets in emission order.
  const std::size_t items = source.num_items();
  // The big scratch arrays are NoInitVector: each is written in parallel right after it is
  // sized (a serial zero-fill of ~150 MB at 1 M tets was a third of the 2-thread time).
  NoInitVector<std::size_t> counts(items), offset;
  oneapi::tbb::parallel_for(Range(0, items, kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) counts[i] = source.count(i);
  });
  exclusive_scan(counts, offset);
  const std::size_t total = offset.back();
  NoInitVector<Triplet> emitted(total);
  oneapi::tbb::parallel_for(Range(0, items, kGrainCheap / 16), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const std::span<Triplet> out(emitted.data() + offset[i], counts[i]);
      source.emit(i, out);
      for (const Triplet& t : out)
        if (t.row >= rows || t.col >= cols) throw InternalError("triplet out of range", std::source_location::current());
    }
  });
  NoInitVector<std::size_t>().swap(counts);
  NoInitVector<std::size_t>().swap(offset);

  // 2. Stable counting sort by row: per-block row histograms, cursors, scatter. Within a row the
  //    triplets keep their emission order.
  const std::size_t block = (total + kBlocks - 1) / kBlocks;
  NoInitVector<std::size_t> cursor(kBlocks * std::size_t{rows});
  oneapi::tbb::parallel_for(Range(0, cursor.size(), kGrainCheap), [&](const Range& r) {
    std::fill(cursor.begin() + std::ptrdiff_t(r.begin()), cursor.begin() + std::ptrdiff_t(r.end()), std::size_t{0});
  });
  oneapi::tbb::parallel_for(Range(0, kBlocks, 1), [&](const Range& r) {
    for (std::size_t b = r.begin(); b != r.end(); ++b)
      for (std::size_t k = b * block; k < std::min(total, (b + 1) * block); ++k) ++cursor[b * rows + emitted[k].row];
  });
  std::vector<std::size_t> row_start(std::size_t{rows} + 1, 0);
  oneapi::tbb::parallel_for(Range(0, rows, kGrainCheap), [&](const Range& r) {
    for (std::size_t row = r.begin(); row != r.end(); ++row) {
      std::size_t sum = 0;
      for (std::size_t b = 0; b < kBlocks; ++b) {
        const std::size_t c = cursor[b * rows + row];
        cursor[b * rows + row] = sum;  // offset of block b inside the row, made absolute below
        sum += c;
      }
      row_start[row + 1] = sum;
    }
  });
  {
    std::vector<std::size_t> per_row(row_start.begin() + 1, row_start.end());
    exclusive_scan(per_row, row_start);
  }
  NoInitVector<Triplet> sorted(total);
  oneapi::tbb::parallel_for(Range(0, kBlocks, 1), [&](const Range& r) {
    for (std::size_t b = r.begin(); b != r.end(); ++b)
      for (std::size_t k = b * block; k < std::min(total, (b + 1) * block); ++k) {
        const Triplet& t = emitted[k];
        sorted[row_start[t.row] + cursor[b * rows + t.row]++] = t;
      }
  });
  NoInitVector<Triplet>().swap(emitted);
  NoInitVector<std::size_t>().swap(cursor);

  // 3. Sort each row by column (stable: duplicates stay in emission order), count the distinct
  //    columns, prefix-sum, and merge duplicates in that order.
  std::vector<std::size_t> distinct(rows, 0);
  oneapi::tbb::parallel_for(Range(0, rows, kGrainCheap / 8), [&](const Range& r) {
    for (std::size_t row = r.begin(); row != r.end(); ++row) {
      auto first = sorted.begin() + std::ptrdiff_t(row_start[row]), last = sorted.begin() + std::ptrdiff_t(row_start[row + 1]);
      std::stable_sort(first, last, [](const Triplet& a, const Triplet& b) { return a.col < b.col; });
      std::size_t n = 0;
      for (auto it = first; it != last; ++it) n += it == first || it->col != (it - 1)->col;
      distinct[row] = n;
    }
  });
  CsrMatrix m;
  m.rows = rows;
  m.cols = cols;
  exclusive_scan(distinct, m.row_ptr);
  m.col.resize(m.row_ptr.back());
  m.val.resize(m.row_ptr.back());
  oneapi::tbb::parallel_for(Range(0, rows, kGrainCheap / 8), [&](const Range& r) {
    for (std::size_t row = r.begin(); row != r.end(); ++row) {
      std::size_t out = m.row_ptr[row];
      for (std::size_t k = row_start[row]; k < row_start[row + 1]; ++k) {
        if (k > row_start[row] && sorted[k].col == sorted[k - 1].col) {
          m.val[out - 1] += sorted[k].value;
        } else {
          m.col[out] = sorted[k].col;
          m.val[out] = sorted[k].value;
          ++out;
        }
      }
    }
  });
  return m;
}

CsrMatrix assemble_csr(index_t rows, index_t cols, std::span<const Triplet> triplets) {
  return assemble_csr(rows, cols, SpanSource(triplets));
}

}  // namespace hexflow::kernels
