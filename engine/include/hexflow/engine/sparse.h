/// CsrMatrix: compressed sparse rows (the type; assembly and solvers live in kernels/sparse).
#pragma once
#include <cstddef>
#include <vector>

#include "hexflow/engine/index.h"
#include "hexflow/engine/no_init_allocator.h"

namespace hexflow {

/// Row r holds the entries row_ptr[r] .. row_ptr[r+1]-1, columns strictly increasing. The
/// entries are NoInitVector: assemblies fill them in parallel, without a serial zero-fill first.
struct CsrMatrix {
  index_t rows = 0;
  index_t cols = 0;
  std::vector<std::size_t> row_ptr;  ///< rows + 1 offsets
  NoInitVector<index_t> col;         ///< nnz column ids
  NoInitVector<double> val;          ///< nnz values

  std::size_t nnz() const { return col.size(); }
};

}  // namespace hexflow
