// Octree over the spheres (thesis §5.2), hierarchy.type=octree.
// Build: the root is the box around all spheres; a node splits at its centre into eight equal
// children until it holds at most octree.leaf spheres or reaches octree.depth levels (root = 1).
// A sphere goes to every child cell it overlaps (grown by a small pad, see octree.cpp); empty
// children are null. Leaves hold lists of sphere ids, so a sphere may be listed in several.
// Traversal is ordered, not the thesis's eight-box-tests-per-node listing: one slab test for the
// root, then at each inner node the ray's interval is cut at the (up to three) split planes it
// crosses, and the child cells are visited in that order, front to back; the walk stops at
// the first child whose entry lies beyond the closest hit found so far. A small per-ray mailbox
// skips re-tests of a sphere listed in several leaves. Counters: boundTests counts the root box
// test and each child cell entered (its interval is the ray/cell test); objectTests counts
// sphere tests actually made. Defaults depth 3, leaf 4: deeper trees were slower on scenes 1
// and 3 (per-cell walking costs more than the sphere tests it saves at ~100 spheres). Planes
// are tested first; the nearest plane hit ends the walk.
#pragma once

#include <memory>

#include "backends/backend.h"

namespace tt {

std::unique_ptr<Backend> makeOctreeBackend(const Scene& scene, const Options& options);

}  // namespace tt
