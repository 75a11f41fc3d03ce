// Rounding margins shared by the scalar reference and every SIMD kernel.
//
// u = 2^-24 is float's unit roundoff. Each constant below is an error bound
// derived in docs/margins.md, multiplied by a safety factor of 1.1 or more
// (each derivation states its own).
// They are what lets `safe`, `exact` and `cone` promise "never rejects an H
// that truly lies in the spherical triangle of the float inputs".
//
// The bounds are all of the form (a few u) x (a length of the triangle), or
// (a few u) absolute where the quantity is a coordinate of a unit vector; none
// is an absolute epsilon on a determinant, which would dilate small triangles
// (a 0.1° triangle has det(Na,Nb,Nc) ~ 1e-6).
#pragma once

namespace glint::margins {

inline constexpr float u = 0x1p-24f;

// Normalizing a vector (pre-scale by the largest |component|, then divide by
// the length) moves it by at most 4.5u; we use delta = 5u below
// (docs/margins.md §1).

// exact (docs/margins.md §2): edge ab accepts h when
//   s (a x (b - a)) . h >= -tau,  tau = min(near, far),
//   near = (exact_corner (1 + g) + exact_edge) (|B-A| + exact_length_slack),
//          g = 1 / (1 - R^2 / 2), R = the larger reach of A and B (< convex_cap_chord),
//   far  = exact_corner ((reach A + reach B) + |B-A| + 3 exact_length_slack)
//          + exact_edge (|B-A| + exact_length_slack).
// exact_corner covers the direction error of one normalization (2u: only the
// per-component roundings turn a vector; the length's rounding scales it,
// which no sign depends on), exact_edge the cross and dot products (6.2u),
// exact_length_slack what normalization does to a tiny chord (|Â - B̂| <=
// computed |B - A| + 9u). Each is the bound times 1.25 or more.
inline constexpr float exact_corner = 2.25f * u;
inline constexpr float exact_edge = 5.5f * u;
inline constexpr float exact_length_slack = 12.0f * u;
// det(A,B,C) itself, for the orientation sign and the degeneracy test:
//   2 exact_corner (|AB| + |BC| + |CA| + 3 exact_length_slack) + degenerate_area |AB| |CA|,
// twice the normalization term, so that a non-degenerate triangle's |det| also
// exceeds what the corners' rounding can move det(a, b, h) for h inside (the
// proof of exact's near form needs it).
inline constexpr float degenerate_area = 8.0f * u;
// A chord shorter than this is < 90° (chord sqrt 2), with room for rounding:
// below it, the farthest point of the triangle from a corner is a corner.
inline constexpr float convex_cap_chord = 1.4f;

// cone: accept iff |H - X|^2 <= lim^2, lim = dmax * (1 + cone_relative) + cone_absolute,
// X = normalize(Na+Nb+Nc), dmax = max |Ni - X|. lim^2 >= cone_hemisphere means
// the cap is no longer convex (half-angle ~90°): accept everything
// (docs/margins.md §3). cone_relative: the lengths of h, X and the farthest
// corner, the float chord, dmax and lim (14.5u); cone_absolute: the direction
// errors of h and that corner (1.70u each) and, for a cap of a few u (a nearly
// degenerate triangle, which exact and place hand to the cone), the
// disagreement of h's and X's lengths (up to 6.5u) across the chord: at most
// 7.34u. Each about 1.1x (16u, 8.5u; cone_absolute was 5u, from a proof that
// left the crossing term out).
inline constexpr float cone_relative = 16.0f * u;
inline constexpr float cone_absolute = 8.5f * u;
inline constexpr float cone_hemisphere = 1.99f;

// safe: a triangle is decided in projection only if all three normals have
// a component of at least safe_min_axis on the projection axis's side
// (within ~75.5° of the axis); the others get the exact test (docs/safe.md §6).
inline constexpr float safe_min_axis = 0.25f;
// safe: each line's intercept is pushed out by
//   mu = safe_absolute + safe_per_bisector / min(|A+B|, |B+C|, |C+A|)
// in projected coordinates. It covers the errors of the one hull point that
// sets b (a far corner: its bisector's normalization and the corners',
// whose turns the bisector divides by |A+B|; 13.6u for a small triangle),
// of g(h') (6.69u) and of b - mu (u). Each normalization is split into its
// scaling, which moves g in proportion to g, and its turn, which g sees
// only across the point: 5.19u, not 6.85u. The bound stays below 22.75u +
// 3u/|A+B| (21.3u for a small triangle, 28.7u at |A+B| = 1/2); the margin
// is at least 1.11 times it for every |A+B| in [1/2, 2] (docs/margins.md §4;
// it was 34u + 6u/|A+B| on a looser count).
inline constexpr float safe_absolute = 25.0f * u;
inline constexpr float safe_per_bisector = 3.5f * u;

}  // namespace glint::margins

namespace glint::margins {

// place()'s great-circle distance test: the far form of exact's tolerance
// (docs/margins.md §5; h is not inside there, so the near form's compensation
// does not apply). spot_corner pays the turns of p, q and h, 1.70u each times
// the true |h - q|, |h - p|, |q - p|, out of the computed chords it
// multiplies. The test decides only when both corner tests fail (else the
// triangle is crossing already), so the computed |h - p|, |h - q| are at
// least spot_absolute = 9u, and a true chord is at most 1.378 times its
// computed one (3.4u of turns is 0.378 of 9u): with |q - p|'s own 3.4u the
// turns need 2.67u (|h - p| + |h - q|) + 1.70u |q - p| to first order, and
// their second-order part (alpha_q - alpha_p) x (alpha_h - alpha_p), at most
// 7.5u^2, adds 0.42u at the least chords: 3.08u; 4u (1.30x; the
// static_assert below ties it to spot_absolute). spot_edge pays the
// arithmetic of q - p, the cross and the dot product, relative to the
// computed vectors ((5.16 + |h - p|) u |q - p| <= 7.16u |q - p|; 8u, 1.12x).
inline constexpr float spot_corner = 4.0f * u;
inline constexpr float spot_edge = 8.0f * u;

// place(): the spot is the cap of angular radius rho around h. A corner or
// edge counts as reached by the spot when it is within rho plus rounding, so
// "outside" (no point of the spot on the triangle) is never claimed wrongly.
// Chord and sine limits are widened by spot_relative and spot_absolute:
// the corner test |h - n|^2 <= reach_chord2 errs by 6.25u relative (the
// mean length of h and n, the subtraction, the dot product, the limit's
// rounding) and 7.34u absolute (the two turns, 1.70u each, and h's and n's
// lengths disagreeing across the chord, which is the whole chord of a spot
// narrower than a rounding); with glint::Mesh's h (w_f * (1 / |w_f|)) 6.875u
// and 7.96u. 8u (1.16x; 1 + 8u + limit_relative must be a float) and 9u
// (1.13x). The near test needs 2 spot_absolute >= 13.9u; the sine limit
// takes spot_relative only (its absolute errors are the tolerance's);
// the great-circle distance test gets exact's tolerance with the actual
// distances |h - corner| plus sin(rho) * (spot_normal + spot_normal_per_length
// * |edge|) for the error of |edge normal| (~2 delta absolute: the corners'
// rounding turns a short chord's direction by up to 2 delta / |edge|);
// the "foot between the corners" test, (p x h).n >= 0, errs towards
// "between" by spot_between * (|n| + |h - p|): the turns of p, q and h
// (3.4u (|n| + |h - p|)), the cross products' and the dot product's
// roundings (sqrt2 u |n| + 2.41u |q - p| |h - p| + 4u |n| |h - p|): at most
// 9.17u (|n| + |h - p|) over every arc and h; 11u, 1.2x (docs/margins.md §5).
inline constexpr float spot_relative = 8.0f * u;
inline constexpr float spot_absolute = 9.0f * u;
// spot_corner's count (above) rests on the computed chords of a corner the
// spot does not reach being at least spot_absolute.
static_assert(double(spot_corner) >= 1.25 * (1.70 * double(u) * (1 + 3.4 * double(u) / double(spot_absolute)) +
                                             1.70 * double(u) * 3.4 * double(u) / (2 * double(spot_absolute)) +
                                             7.5 * double(u) * double(u) / (2 * double(spot_absolute))),
              "spot_corner no longer covers the great-circle test's turns at the least computed chords");
inline constexpr float spot_normal = 16.0f * u;
inline constexpr float spot_normal_per_length = 10.0f * u;
inline constexpr float spot_between = 11.0f * u;

}  // namespace glint::margins

namespace glint::margins {

// glint::Mesh (docs/margins.md §6, docs/mesh.md §3). The halfway vector at a ball's centre c is
// w_f = fl(l_f + v_f), l_f and v_f the normalized float directions to the
// light and the eye; over the ball, h(p) stays within asin(sigma) of w_f's
// direction, sigma = fl((chord_L + chord_V + turn_absolute) / |w_f|) *
// (1 + turn_relative), where chord_X = x (1 + x^2 / 2), x = r / |X - c|.
// turn_absolute bounds |w_f - w(c)| (15u: each direction 6.5u, the rounding
// of source - c and of the pre-scale turning it by 2u, the normalization
// 4.5u; the sum's, 2u); turn_relative the relative error of the sines (7.5u,
// times 5/3 through the chord), the chords, their sum, 1/|w_f| and the
// products (21.8u).
inline constexpr float turn_absolute = 19.0f * u;
// chord_of_turn() bounds the turn only for a float sine at most this: the true
// sine is at most the float one times (1 + 7.5u), so a source inside the ball
// (true sine above 1, h's turn unbounded) can read as a float sine of 1, and
// (1 - 8u)(1 + 7.5u) < 1 keeps every float sine the limit admits a true one
// below 1 (docs/margins.md §6, "The quotient").
inline constexpr float sight_sine_limit = 1.0f - 8.0f * u;
inline constexpr float turn_relative = 26.0f * u;
// The spot limits widened by that turn are computed per lane in float:
// (chord(rho) + chord(sigma)) * (1 + spot_relative + limit_relative) +
// spot_absolute, likewise the sine. limit_relative covers the 4.7u of those
// few float operations (6u: 1 + spot_relative + limit_relative stays a float).
inline constexpr float limit_relative = 6.0f * u;
// Cluster level: (cluster, light) is decided "not reached" when
// axis . h_f < cos(theta + rho + asin(sigma)) - cluster_cosine. Each float
// operation counted once, weighted by how much it moves the result: the
// cosine formed from the cone's and the spot's cos/sin (6.5u, with the
// rounding up of cos rho), axis . h_f (8.5u: the axis's length, h_f's
// normalization, the products and sums) and the final subtraction (u); 16u
// in all, reached only where theta, rho and sigma all vanish
// (docs/margins.md §6). 18u is 1.125x; 44u before that count. Only while
// sigma <= cluster_max_turn, which keeps sqrt(1 - sigma^2) well-conditioned.
inline constexpr float cluster_cosine = 18.0f * u;
inline constexpr float cluster_max_turn = 0.5f;
// Triangle level, before the placement test: the triangle's cone cap (the
// cone rule's, radius `limit` about X) holds its spherical triangle, so no
// normal is within the widened reach of h when |h - X| > (limit + reach) *
// (1 + beyond_relative) + beyond_absolute: h's and X's lengths (3.5u each)
// count half, relative (the chord meets them at half its angle), the
// subtraction, dot product, sum, products and the square 6u relative (9.5u
// in all; 12u, 1.26x, since 1 + 11u is no float); h's direction (u) and the
// two lengths' disagreement, which can only lengthen the chord sideways
// (1.4u: S >= spot_absolute + cone_absolute = 17.5u), absolute (2.4u; 3u,
// 1.25x).
inline constexpr float beyond_relative = 12.0f * u;
inline constexpr float beyond_absolute = 3.0f * u;

}  // namespace glint::margins
