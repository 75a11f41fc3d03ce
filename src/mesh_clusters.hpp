// The clusters of Mesh::build (docs/mesh.md §2, "Clusters"): meshoptimizer's
// meshlets, grown within spatial pieces of the mesh so that the pieces can
// run on oneTBB's workers and their arrays stay in cache.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "glint/mesh.hpp"

namespace glint::detail {

// Triangles per meshoptimizer call, at most: the good triangles are cut in
// halves at the median of their centroids, along the longest side of the
// half's box, until no piece holds more. The cut depends on the mesh alone,
// so the clusters do not depend on Threads.
inline constexpr std::size_t kClusterPieceTriangles = std::size_t{1} << 17;

struct MeshClusters {
  std::vector<std::uint32_t> order;  // the triangles, cluster by cluster
  std::vector<std::uint32_t> first;  // cluster k is order[first[k], first[k + 1]); one entry more
  std::size_t count() const { return first.empty() ? 0 : first.size() - 1; }
};

// Clusters of at most mesh::max_cluster_triangles of the triangles `good`
// (ascending; their corners' positions finite and within ±2^60), every one
// of them once: meshopt_buildMeshlets on each piece, in piece order. A
// piece's triangles keep their ascending order, and the vertices they use
// are renumbered 0, 1, ... in ascending order (which changes none of
// meshopt's choices: they depend on the triangles' order, never on vertex
// numbers), so a mesh of one piece gets exactly meshopt's clusters of the
// whole mesh. Linear in the piece's triangles, whatever the vertex numbers.
// (`piece_limit` other than kClusterPieceTriangles: the tests' small pieces.)
MeshClusters cluster_triangles(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices,
                               const std::vector<std::uint32_t>& good, Threads threads,
                               std::size_t piece_limit = kClusterPieceTriangles);

// The pieces alone, in cluster order, each ascending.
std::vector<std::vector<std::uint32_t>> cluster_pieces(std::span<const glm::vec3> positions,
                                                       std::span<const std::uint32_t> indices,
                                                       const std::vector<std::uint32_t>& good, Threads threads,
                                                       std::size_t piece_limit = kClusterPieceTriangles);

}  // namespace glint::detail
