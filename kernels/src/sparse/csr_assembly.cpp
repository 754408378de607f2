#include "hexflow/kernels/sparse/csr_assembly.h"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_scan.h>
#include <oneapi/tbb/parallel_sort.h>

#include <algorithm>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"

namespace hexflow::kernels {

namespace {
using Range = oneapi::tbb::blocked_range<std::size_t>;

// Exclusive prefix sum of `v` into `out` (out.size() == v.size() + 1), in parallel.
void exclusive_scan(const std::vector<std::size_t>& v, std::vector<std::size_t>& out) {
  out.assign(v.size() + 1, 0);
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

// A triplet with its position in emission order: sorting by (row, col, seq) is a total order,
// so duplicates are summed in emission order whatever the thread count.
struct Keyed {
  std::uint64_t rc;
  std::size_t seq;
  double value;
  bool operator<(const Keyed& o) const { return rc < o.rc || (rc == o.rc && seq < o.seq); }
};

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
  const std::size_t items = source.num_items();
  std::vector<std::size_t> counts(items), offset;
  oneapi::tbb::parallel_for(Range(0, items, kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) counts[i] = source.count(i);
  });
  exclusive_scan(counts, offset);
  const std::size_t total = offset.back();

  std::vector<Keyed> keyed(total);
  oneapi::tbb::parallel_for(Range(0, items, kGrainCheap / 16), [&](const Range& r) {
    std::vector<Triplet> buf;
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      buf.resize(counts[i]);
      source.emit(i, buf);
      for (std::size_t k = 0; k < buf.size(); ++k) {
        const Triplet& t = buf[k];
        if (t.row >= rows || t.col >= cols) throw InternalError("triplet out of range", std::source_location::current());
        keyed[offset[i] + k] = {(std::uint64_t{t.row} << 32) | t.col, offset[i] + k, t.value};
      }
    }
  });
  oneapi::tbb::parallel_sort(keyed.begin(), keyed.end());

  // Runs of equal (row, col) become one entry; `first[k]` numbers the runs.
  std::vector<std::size_t> is_first(total), run;
  oneapi::tbb::parallel_for(Range(0, total, kGrainCheap), [&](const Range& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k) is_first[k] = k == 0 || keyed[k].rc != keyed[k - 1].rc;
  });
  exclusive_scan(is_first, run);
  const std::size_t nnz = run.back();

  CsrMatrix m;
  m.rows = rows;
  m.cols = cols;
  m.col.resize(nnz);
  m.val.resize(nnz);
  oneapi::tbb::parallel_for(Range(0, total, kGrainCheap), [&](const Range& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k) {
      if (!is_first[k]) continue;
      double sum = keyed[k].value;
      for (std::size_t j = k + 1; j < total && keyed[j].rc == keyed[k].rc; ++j) sum += keyed[j].value;
      m.col[run[k]] = static_cast<index_t>(keyed[k].rc & 0xffffffffu);
      m.val[run[k]] = sum;
    }
  });
  // Row starts: the first entry whose row is >= r, found by binary search over the runs.
  m.row_ptr.resize(std::size_t{rows} + 1);
  std::vector<index_t> entry_row(nnz);
  oneapi::tbb::parallel_for(Range(0, total, kGrainCheap), [&](const Range& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k)
      if (is_first[k]) entry_row[run[k]] = static_cast<index_t>(keyed[k].rc >> 32);
  });
  oneapi::tbb::parallel_for(Range(0, std::size_t{rows} + 1, kGrainCheap), [&](const Range& r) {
    for (std::size_t row = r.begin(); row != r.end(); ++row)
      m.row_ptr[row] = static_cast<std::size_t>(
          std::lower_bound(entry_row.begin(), entry_row.end(), static_cast<index_t>(std::min<std::size_t>(row, rows))) -
          entry_row.begin());
  });
  m.row_ptr[rows] = nnz;
  return m;
}

CsrMatrix assemble_csr(index_t rows, index_t cols, std::span<const Triplet> triplets) {
  return assemble_csr(rows, cols, SpanSource(triplets));
}

}  // namespace hexflow::kernels
