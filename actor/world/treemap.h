// Squarified treemap (Bruls, Huizing, van Wijk, "Squarified Treemaps", 2000).
//
// Divides a rectangle into one rectangle per area so that the pieces are close to square. Areas
// are taken largest first (or as given, TreemapOrder); each row of pieces is laid along the shorter side of the rectangle
// that is still free, and a piece joins the current row as long as that does not make the row's
// worst aspect ratio worse. A finished row is a column at the free rectangle's left edge (x0)
// when the free rectangle is at least as wide as it is deep, otherwise a strip at its bottom
// edge (y0); pieces in a row run from y0 (resp. x0) upwards.
//
// Exact tiling: neighbouring pieces share edge coordinates computed once (never recomputed from a
// sum), and the last piece of a row and the last row end exactly on the rectangle's edges, so
// the pieces tile `bounds` with no gaps or overlaps even in float.
//
// Deterministic: ties between equal areas are broken by input index (no reliance on how a
// standard library sorts equal elements); arithmetic is double.
#pragma once

#include <vector>

#include "actor/world/world.h"

namespace qs {

// The order in which pieces are laid: the paper's largest first, or as given (what the Python
// squarify package does with unsorted sizes, as one public floor-plan generator passes them).
enum class TreemapOrder { kLargestFirst, kAsGiven };

// One Rect per input area, in input order (result[i] has area areas[i], up to rounding). The
// areas must be positive and finite; they are scaled by a common factor so that they sum to
// bounds.Area() (callers need not normalise exactly). Throws std::invalid_argument on a
// non-positive or non-finite area or an empty bounds rectangle. Empty input gives empty output.
std::vector<Rect> SquarifiedTreemap(const std::vector<double>& areas, const Rect& bounds,
                                    TreemapOrder order = TreemapOrder::kLargestFirst);

// max(width / depth, depth / width) >= 1; infinite for a degenerate rectangle.
double AspectRatio(const Rect& r);

}  // namespace qs
