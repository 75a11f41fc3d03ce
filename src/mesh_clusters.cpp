// Mesh::build's clusters (src/mesh_clusters.hpp; docs/mesh.md §2, "Clusters").
#include "mesh_clusters.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <memory>

#include <glm/common.hpp>

#include "kernels/mesh_layout.hpp"
#include "parallel_ranges.hpp"

namespace glint::detail {
namespace {

// meshopt_buildMeshlets' vertex limit per cluster (its maximum is 255): three
// per triangle, so that meshes whose triangles share no vertex (STL files,
// flat-shaded exports) still fill clusters of 64 triangles; a connected grid
// patch of 64 triangles needs about 45.
constexpr std::size_t kMaxClusterVertices = 3 * mesh::max_cluster_triangles;
// meshopt's weight of its triangles' face-normal cone against compactness.
constexpr float kConeWeight = 0.5f;
// Corners of one vertex under one local number (cluster_piece): a bound on
// the triangles meshopt scans around a cluster vertex, far above a welded
// mesh's valence of about 6.
constexpr std::size_t kMaxLocalUses = 64;

// One piece's clusters: its triangles (ascending), the vertices they use
// numbered 0, 1, ... in ascending order, given to meshopt, whose clusters
// name each triangle by its three local vertices; the triangle is found
// again among those whose first corner is that vertex.
MeshClusters cluster_piece(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices,
                           const std::vector<std::uint32_t>& tris) {
  const std::size_t m = tris.size(), corners = 3 * m;
  // Local numbers in ascending order of the mesh's vertex numbers: the
  // corners as (vertex, corner) keys, radix-sorted by vertex, 11 bits a pass
  // (as many passes as the mesh's vertex numbers need). Linear in the corners
  // whatever the numbers are; a hash table here (the first version) let
  // crafted vertex numbers collide into one probe run, quadratic: 50 s for
  // one piece of 2^17 triangles.
  std::vector<std::uint64_t> keys(corners), sorted(corners);
  for (std::size_t i = 0; i < corners; ++i)
    keys[i] = std::uint64_t(indices[3 * std::size_t(tris[i / 3]) + i % 3]) << 32 | i;
  constexpr int kDigit = 11;
  const int bits = std::bit_width(std::uint32_t(positions.size() - 1));
  for (int shift = 32; shift < 32 + bits; shift += kDigit) {
    std::vector<std::uint32_t> start((std::size_t{1} << kDigit) + 1, 0);
    for (const std::uint64_t k : keys) ++start[(k >> shift & ((1u << kDigit) - 1)) + 1];
    for (std::size_t d = 1; d < start.size(); ++d) start[d] += start[d - 1];
    for (const std::uint64_t k : keys) sorted[start[k >> shift & ((1u << kDigit) - 1)]++] = k;
    keys.swap(sorted);
  }
  sorted = {};
  // A vertex gets a new local number every kMaxLocalUses corners (in
  // triangle order): meshopt scans every triangle around each of a
  // cluster's vertices at every step, and the triangle lookup below every
  // triangle whose first corner it is, so one vertex of a high valence made
  // both quadratic (a fan of 100K triangles around one vertex took 42 s,
  // the same triangle 100K times 152 s). Meshes whose vertices have at most
  // kMaxLocalUses corners in a piece (all but such fans) are numbered as
  // before.
  std::vector<std::uint32_t> local(corners);
  std::vector<glm::vec3> local_positions;
  local_positions.reserve(m);  // (a welded mesh has about half as many vertices as triangles)
  std::size_t uses = 0;
  for (std::size_t j = 0; j < corners; ++j) {
    const std::uint32_t v = std::uint32_t(keys[j] >> 32);
    if (j == 0 || v != std::uint32_t(keys[j - 1] >> 32) || uses == kMaxLocalUses) {
      local_positions.push_back(positions[v]);
      uses = 0;
    }
    ++uses;
    local[std::uint32_t(keys[j])] = std::uint32_t(local_positions.size() - 1);
  }
  keys = {};
  const std::size_t vertices = local_positions.size();

  const std::size_t bound = meshopt_buildMeshletsBound(corners, kMaxClusterVertices, mesh::max_cluster_triangles);
  std::vector<meshopt_Meshlet> lets(bound);
  // (Written by meshopt before they are read: not zero-filled.)
  const auto let_vertices = std::make_unique_for_overwrite<unsigned[]>(bound * kMaxClusterVertices);
  const auto let_triangles = std::make_unique_for_overwrite<unsigned char[]>(bound * mesh::max_cluster_triangles * 3);
  lets.resize(meshopt_buildMeshlets(lets.data(), let_vertices.get(), let_triangles.get(), local.data(), corners,
                                    &local_positions[0].x, vertices, sizeof(glm::vec3), kMaxClusterVertices,
                                    mesh::max_cluster_triangles, kConeWeight));

  // The piece's triangles by first corner (compressed rows), to find each one.
  std::vector<std::uint32_t> row(vertices + 1, 0), by_first(m);
  for (std::size_t j = 0; j < m; ++j) ++row[local[3 * j] + 1];
  for (std::size_t v = 0; v < vertices; ++v) row[v + 1] += row[v];
  {
    std::vector<std::uint32_t> next(row.begin(), row.end() - 1);
    for (std::size_t j = 0; j < m; ++j) by_first[next[local[3 * j]]++] = std::uint32_t(j);
  }
  std::vector<std::uint8_t> taken(m, 0);
  MeshClusters out;
  out.order.reserve(m);
  out.first.reserve(lets.size() + 1);
  out.first.push_back(0);
  for (const meshopt_Meshlet& let : lets) {
    for (std::size_t i = 0; i < let.triangle_count; ++i) {
      const unsigned char* corner = &let_triangles[let.triangle_offset + 3 * i];
      const std::uint32_t a = let_vertices[let.vertex_offset + corner[0]],
                          b = let_vertices[let.vertex_offset + corner[1]],
                          c = let_vertices[let.vertex_offset + corner[2]];
      for (std::uint32_t r = row[a]; r < row[a + 1]; ++r) {
        const std::uint32_t j = by_first[r];
        if (!taken[j] && local[3 * j + 1] == b && local[3 * j + 2] == c) {
          taken[j] = 1;
          out.order.push_back(tris[j]);
          break;
        }
      }
    }
    if (out.order.size() > out.first.back()) out.first.push_back(std::uint32_t(out.order.size()));
  }
  // meshopt emits every triangle once; should a future version not, the
  // rest still gets clusters of its own, in order.
  for (std::size_t j = 0; j < m; ++j)
    if (!taken[j]) {
      if (out.order.size() - out.first.back() == mesh::max_cluster_triangles)
        out.first.push_back(std::uint32_t(out.order.size()));
      out.order.push_back(tris[j]);
    }
  if (out.order.size() > out.first.back()) out.first.push_back(std::uint32_t(out.order.size()));
  return out;
}

}  // namespace

std::vector<std::vector<std::uint32_t>> cluster_pieces(std::span<const glm::vec3> positions,
                                                       std::span<const std::uint32_t> indices,
                                                       const std::vector<std::uint32_t>& good, Threads threads,
                                                       std::size_t piece_limit) {
  const std::size_t n = good.size();
  piece_limit = std::max<std::size_t>(1, piece_limit);
  if (n <= piece_limit) return {good};
  // Each triangle as three times its centroid (the cuts need only an order)
  // and its place in `good`, together, so that the cuts read and move them
  // in place.
  struct Point {
    glm::vec3 c;
    std::uint32_t i;
  };
  std::vector<Point> points(n);
  for_ranges((n + 65535) / 65536, threads, 1, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = 65536 * b; i < std::min(n, 65536 * e); ++i) {
      const std::size_t t = good[i];
      points[i] = {positions[indices[3 * t]] + positions[indices[3 * t + 1]] + positions[indices[3 * t + 2]],
                   std::uint32_t(i)};
    }
  });
  // Cut in rounds: each round halves every piece that is still too large
  // (the halves stay where the piece was in `points`, so the pieces end in
  // the order of the cuts' tree).
  struct Piece {
    std::size_t begin, end;
  };
  std::vector<Piece> pieces{{0, n}};
  for (bool cut = true; cut;) {
    cut = false;
    std::vector<Piece> next(2 * pieces.size(), Piece{0, 0});
    for_ranges(pieces.size(), threads, 1, [&](std::size_t b, std::size_t e) {
      for (std::size_t p = b; p < e; ++p) {
        const Piece piece = pieces[p];
        if (piece.end - piece.begin <= piece_limit) {
          next[2 * p] = piece;
          continue;
        }
        glm::vec3 lo(INFINITY), hi(-INFINITY);
        for (std::size_t k = piece.begin; k < piece.end; ++k)
          lo = glm::min(lo, points[k].c), hi = glm::max(hi, points[k].c);
        const glm::vec3 side = hi - lo;
        const int axis = side.x >= side.y && side.x >= side.z ? 0 : side.y >= side.z ? 1 : 2;
        // Ties by triangle: the cut is the same on every standard library.
        const auto before = [axis](const Point& u, const Point& v) {
          return u.c[axis] < v.c[axis] || (u.c[axis] == v.c[axis] && u.i < v.i);
        };
        const std::size_t middle = piece.begin + (piece.end - piece.begin) / 2;
        std::nth_element(points.begin() + std::ptrdiff_t(piece.begin), points.begin() + std::ptrdiff_t(middle),
                         points.begin() + std::ptrdiff_t(piece.end), before);
        next[2 * p] = {piece.begin, middle};
        next[2 * p + 1] = {middle, piece.end};
      }
    });
    pieces.clear();
    for (const Piece& piece : next)
      if (piece.end > piece.begin) {
        cut = cut || piece.end - piece.begin > piece_limit;
        pieces.push_back(piece);
      }
  }
  // Each piece's triangles in ascending order: a counting sort by piece.
  std::vector<std::uint32_t> piece_of(n);
  for (std::size_t p = 0; p < pieces.size(); ++p)
    for (std::size_t k = pieces[p].begin; k < pieces[p].end; ++k) piece_of[points[k].i] = std::uint32_t(p);
  points = {};
  std::vector<std::vector<std::uint32_t>> out(pieces.size());
  for (std::size_t p = 0; p < pieces.size(); ++p) out[p].reserve(pieces[p].end - pieces[p].begin);
  for (std::size_t i = 0; i < n; ++i) out[piece_of[i]].push_back(good[i]);
  return out;
}

MeshClusters cluster_triangles(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices,
                               const std::vector<std::uint32_t>& good, Threads threads, std::size_t piece_limit) {
  MeshClusters out;
  out.first.push_back(0);
  if (good.empty()) return out;
  const std::vector<std::vector<std::uint32_t>> pieces = cluster_pieces(positions, indices, good, threads, piece_limit);
  std::vector<MeshClusters> parts(pieces.size());
  // (A piece is milliseconds of work: one a range, as for the cuts.)
  for_ranges(pieces.size(), threads, 1, [&](std::size_t b, std::size_t e) {
    for (std::size_t p = b; p < e; ++p) parts[p] = cluster_piece(positions, indices, pieces[p]);
  });
  out.order.reserve(good.size());
  for (const MeshClusters& part : parts) {
    const std::uint32_t base = std::uint32_t(out.order.size());
    out.order.insert(out.order.end(), part.order.begin(), part.order.end());
    for (std::size_t k = 1; k < part.first.size(); ++k) out.first.push_back(base + part.first[k]);
  }
  return out;
}

}  // namespace glint::detail
