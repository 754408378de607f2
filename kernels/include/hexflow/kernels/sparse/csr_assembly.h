/// Parallel, lock-free, deterministic assembly of a CSR matrix from per-item contributions:
/// count per item, prefix-sum, fill triplets; a stable counting sort by row (per-block
/// histograms, prefix sums, per-row cursors); sort each row by column, merge duplicates in
/// emission order. The same items give the same bits at any thread count. About 32 B of
/// scratch per triplet.
#pragma once
#include <cstddef>
#include <span>
#include <vector>

#include "hexflow/engine/sparse.h"

namespace hexflow::kernels {

struct Triplet {
  index_t row;
  index_t col;
  double value;
};

/// Items emit their triplets into a span of the size they announced.
class TripletSource {
 public:
  virtual ~TripletSource() = default;
  virtual std::size_t num_items() const = 0;
  virtual std::size_t count(std::size_t item) const = 0;             ///< triplets of this item
  virtual void emit(std::size_t item, std::span<Triplet> out) const = 0;  ///< exactly count(item)
};

/// rows x cols matrix holding the sum of all triplets; entries that sum to exactly 0 are kept
/// (the pattern stays that of the contributions). Throws InternalError on out-of-range triplets.
CsrMatrix assemble_csr(index_t rows, index_t cols, const TripletSource& source);

/// Convenience for an explicit triplet list (emission order = list order).
CsrMatrix assemble_csr(index_t rows, index_t cols, std::span<const Triplet> triplets);

}  // namespace hexflow::kernels
