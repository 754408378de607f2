/// CsrMatrix: compressed sparse rows (the type; assembly and solvers live in kernels/sparse).
#pragma once
#include <cstddef>
#include <vector>

#include "hexflow/engine/index.h"

namespace hexflow {

/// Row r holds the entries row_ptr[r] .. row_ptr[r+1]-1, columns strictly increasing.
struct CsrMatrix {
  index_t rows = 0;
  index_t cols = 0;
  std::vector<std::size_t> row_ptr;  ///< rows + 1 offsets
  std::vector<index_t> col;          ///< nnz column ids
  std::vector<double> val;           ///< nnz values

  std::size_t nnz() const { return col.size(); }
};

}  // namespace hexflow
