// rock/lod.hpp — levels of detail: the rock simplified to ½ⁿ of its triangles (n = 1 … 4) with
// meshoptimizer's error-bounded edge-collapse simplifier (meshopt_simplify, quadric error; never
// the sloppy one), each level from the one before it, or from level 0 when that fails.
//
// Every level stays a closed, consistently oriented 2-manifold without self-intersections, as
// the full rock is, and without slivers (it need not stay star-shaped: a collapse on a steep
// flank may tilt a triangle past the origin's ray without folding anything). A level that fails
// the check is made again with another target within ±10 % of ½ⁿ (another sequence of
// collapses), and if none passes it repeats the one before it. The error is meshoptimizer's measure of the
// deformation, added up along the chain and given as a fraction of the rock's size.
#pragma once

#include <string>
#include <vector>

#include "rock/mesh.hpp"
#include "rock/params.hpp"
#include "rock/vertex_buffer.hpp"

namespace rock {

constexpr int kMaxLod = 4;

struct LodLevel {
  Mesh mesh;
  double error = 0;  // upper bound of the deformation from level 0, relative to the longest extent
};

// Levels 0 … `levels` of `full` (level 0 is `full` itself). `crease_degrees` marks the creases of
// each simplified level again (the full mesh's own creases do not survive collapses); 180: none.
std::vector<LodLevel> lod_chain(const Mesh& full, int levels, double crease_degrees);

// The same from a subdivided rock's own hierarchy, for `full` as generate() made it with at least
// ⌈levels / 2⌉ steps of subdivision: inflation's (rock/inflate.hpp) or chipping's
// (`subdivisions`, rock/chip.hpp), which both make triangle t's children as 4t … 4t + 3, child
// i < 3 at t's corner i and child 4t + 3 in the centre, so every coarser step can be read off
// `full`'s own triangle list. Level 2k is the rock k steps coarser, its vertices level 0's own
// (a subset, in place: every operation after subdivision moves a vertex by a function of its own
// position); level 2k − 1 is that rock with its triangles paired across edges and each pair split
// at the midpoint the next step made there, so twice its triangles (but for the few a maximal
// matching leaves single). Every level is closed, outward and free of self-intersections by the
// star-shape argument: its triangles, seen from the origin, subdivide the coarsest level's, and
// each vertex lies on its own ray. No level equals the one before; no simplifier runs, so the
// chain costs a few copies. The error: the largest detail each dropped step added (a new vertex's
// distance from its edge's midpoint), summed over the dropped steps, relative to the longest
// extent.
//
// What the levels are apart from positions is a function of level 0's triangles alone (its
// ChainTopology: each level's vertices, level 0's in first use, its triangles over them and
// their adjacency, and each dropped step's new vertices, for the error). `topology`, when given,
// must be that of full's triangles; without it the chain makes its own, with adjacency only
// where creases need it.
struct ChainTopology {
  struct Level {
    std::vector<std::uint32_t> vertices;
    std::vector<Triangle> triangles;
    std::vector<std::uint32_t> neighbours;  // edge_neighbours (rock/topology.hpp), for the creases; or empty
  };
  std::vector<Level> levels;                                     // 1, 2 …
  std::vector<std::vector<std::array<std::uint32_t, 3>>> steps;  // steps[k]: (a, b, m) of each edge once
};
ChainTopology chain_topology(const std::vector<Triangle>& full, std::size_t vertex_count, bool adjacency,
                             int levels);  // levels 1 … `levels`
std::vector<LodLevel> hierarchy_chain(const Mesh& full, int levels, double crease_degrees,
                                      const ChainTopology* topology = nullptr);
// Its levels 1 … `levels` alone (level 0, `full`, is not copied).
std::vector<LodLevel> hierarchy_levels_of(const Mesh& full, int levels, double crease_degrees,
                                          const ChainTopology* topology = nullptr);

// An inflated rock's chain topology depends on its base and iterations alone (its levels are the
// same for every seed): made once per process and shared, like its subdivision, up to
// kSharedChainIterations (about 2.4 MB for an icosahedron at iterations 6, 7 MB for every base
// and depth, counted from the sizes); nullptr beyond, where the rest of such a rock's work dwarfs
// making it.
inline constexpr int kSharedChainIterations = 6;
const ChainTopology* shared_chain_topology(Base base, int iterations);

// hierarchy_levels_of() for the whole inflated rock of `base` and `iterations`, from what its
// base and depth share: the shared chain topology up to kSharedChainIterations; one step deeper,
// that depth's (the rock's levels 2 … 4 are its levels, over the same vertex ids, and level 1
// splits the shared matching of the step one coarser at the rock's own midpoints: about 3.5 MB
// more for an icosahedron, 7.7 MB for every base); deeper still, its own. The same levels, bit
// for bit, as hierarchy_levels_of() makes from the rock's own triangles.
std::vector<LodLevel> inflated_levels(const Mesh& full, Base base, int iterations, int levels, double crease_degrees);

// hierarchy_chain()'s levels 1 … `levels` as triangles over `full`'s own vertices, each with its
// ancestor among the triangles of the coarsest level (⌈levels / 2⌉ steps up): what a textured
// rock needs to give every level the charts of one atlas.
struct HierarchyLevel {
  std::vector<Triangle> triangles;
  std::vector<std::uint32_t> origin;
  double error = 0;
};
std::vector<HierarchyLevel> hierarchy_levels(const Mesh& full, int levels);

// Levels 0 … `levels` of a vertex buffer split from `full` at chart seams and creases (a textured
// rock's: vb.source names each vertex's vertex in `full`), as index buffers over vb's own
// vertices, so that every level keeps level 0's UVs, tangents and normals and shares its atlas
// and maps. meshoptimizer's simplifier keeps seams: a collapse along one moves both sides, none
// crosses it. The same targets, checks (on the rock with its seams closed), retries and error as
// lod_chain().
struct BufferLod {
  std::vector<std::uint32_t> indices;
  double error = 0;
};
std::vector<BufferLod> seam_preserving_lods(const VertexBuffer& vb, const Mesh& full, int levels);

// "" when the mesh is a closed, consistently oriented 2-manifold (every directed edge once, and
// its reverse) with positive volume and no two triangles without a shared vertex intersecting
// (separating-axis test over a uniform grid); else what breaks.
std::string check_closed_manifold(const Mesh& mesh);
std::string check_no_self_intersections(const Mesh& mesh);

}  // namespace rock
