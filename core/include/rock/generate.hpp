// rock/generate.hpp — parameters in, finished mesh out: the one entry point of generation.
//
// generate() runs the method (sphere inflation or corner chipping), the roughness pass, the detail
// stage (rock/detail.hpp) and the pose, and scales the rock so that its longest extent is `size`
// metres. Pure and reentrant: any number of threads
// may call it at once, and the same Params give the same mesh, bit for bit, everywhere.
#pragma once

#include <vector>

#include "rock/lod.hpp"
#include "rock/mesh.hpp"
#include "rock/params.hpp"

namespace rock {

// Preconditions: validate(params) succeeded (parse_params guarantees it); asserted in debug builds.
// With lod > 0 it is level `lod` of coarser_levels() of the full rock.
Mesh generate(const Params& params);

// Levels 1 … `levels` of the rock whose full mesh (lod=0) is `full`, made as generate() makes
// them: the same bytes as asking for each level on its own. Level 0 is `full` itself, not copied.
std::vector<LodLevel> coarser_levels(const Mesh& full, const Params& params, int levels);

// Levels 0 … `levels`: a copy of `full`, then coarser_levels().
std::vector<LodLevel> rock_lods(const Mesh& full, const Params& params, int levels);

// Whether rock_lods() takes every level of such a rock from its subdivision hierarchy (inflation
// from iterations 3 on) rather than from the simplifier: then the levels cost a few times
// generation whatever the rock's size, so a server needs no cap below its largest rock for them.
bool levels_from_hierarchy(const Params& params);

// The roughness pass (thesis 5.1.2): every vertex moves along its own ray by
// roughness · extent · fBm(p), 5 octaves of the seeded gradient noise. It moves radially rather
// than along the vertex normal so that the star-shape argument of rock/inflate.hpp still holds;
// on a rock that is nearly convex the two directions differ little.
void roughen(Mesh& mesh, double roughness, std::uint64_t seed);

// pose=standing: the rock turned so that its longest axis (x, where both methods lay it) is
// vertical (y).
void stand_up(Mesh& mesh);

// Scales the mesh about the origin so its longest bounding-box extent is `size`.
void scale_to_size(Mesh& mesh, double size);

}  // namespace rock
