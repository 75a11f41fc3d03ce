// IndexInspector: NormalIndex's layout as plain arrays, for the tests that
// compare two builds entry for entry (a threaded build against the calling
// thread's: tests/test_index.cpp). Not part of the public API.
#pragma once

#include <cstdint>
#include <vector>

#include "glint/index.hpp"

namespace glint::detail {

struct IndexInspector {
  // Cells: each record's triangle, in record order (cell by cell).
  static std::vector<std::uint32_t> record_ids(const NormalIndex& index);
  // Cells: each record's encoded cap (8 bytes: src/record_caps.hpp), in
  // record order.
  static std::vector<std::uint8_t> record_caps(const NormalIndex& index);
  // Cells: the first record of each cell, and one past the last.
  static std::vector<std::uint32_t> cell_begin(const NormalIndex& index);
  // Each record's (cells) or triangle's (scans) three corner normals as
  // indices into the corner table (empty when it is flat).
  static std::vector<std::uint32_t> corner_indices(const NormalIndex& index);
  // IndexStrategy::scan: the triangle at each scan position.
  static std::vector<std::uint32_t> scan_order(const NormalIndex& index);
};

}  // namespace glint::detail
