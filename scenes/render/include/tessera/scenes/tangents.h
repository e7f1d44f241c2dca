// The vertex attributes glTF tells a client to compute when a file leaves them out.
//
// - NORMAL absent: "client implementations MUST calculate flat normals" (glTF 2.0, 3.7.2.1).
//   withFlatNormals() gives every triangle its own three vertices with the face normal.
// - TANGENT absent while a material uses a normal texture: "client implementations SHOULD
//   calculate tangents using default MikkTSpace algorithms with the specified vertex positions,
//   normals, and texture coordinates associated with the normal texture".
//   mikkTSpaceCornerTangents() follows Morten Mikkelsen's algorithm as his thesis ("Simulation of
//   Wrinkled Surfaces Revisited", 2008) and the reference implementation's documentation describe
//   it, for triangles:
//     1. weld corners whose position, normal and texture coordinate are equal;
//     2. per triangle, the first-order derivatives dP/ds and dP/dt from positions and texture
//        coordinates, normalised, and the orientation (sign of the signed texture-space area);
//        triangles with zero texture area or zero derivatives "group with any";
//     3. per welded vertex, groups: the triangles around it that are connected across shared
//        edges and have the same orientation (vertices split where the handedness differs);
//     4. per group, the angle-weighted average of the triangles' dP/ds and dP/dt, each first
//        projected onto the tangent plane of the vertex normal, then normalised;
//     5. triangles with two coincident positions copy the result of another corner of the vertex.
//   The tangent is the averaged dP/ds; w = +1 or -1 is the group's orientation, expressed in glTF's
//   convention (texture coordinate origin at the top-left, bitangent = cross(normal, tangent) * w
//   points towards decreasing t, the +Y "green up" direction of glTF normal maps). See
//   docs/scenes.md for how close this comes to the tangents real exporters write.
//
// All arithmetic is float, like the reference implementation's, with angles from an arc cosine made
// of basic IEEE operations (no libm), so the results are the same bits on every CPU.
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "tessera/scenes/scene.h"

namespace tessera::scene {

/// Per-corner MikkTSpace tangents of a triangle list: 3 per triangle, in the order of
/// `p.indices`; xyz unit length (or (1, 0, 0) where nothing defines a direction), w = +1 or -1.
/// Needs p.normals and p.texcoords[uvSet] for every position; throws std::invalid_argument
/// otherwise.
std::vector<glm::vec4> mikkTSpaceCornerTangents(const Primitive& p, int uvSet);

/// `p` with generated tangents (replacing any it has): where the corners that share a vertex get
/// different tangents, the vertex is split (copied with all its attributes) so that every corner
/// keeps its own. Triangle order, and so gl_PrimitiveID, is unchanged. Same requirements as
/// mikkTSpaceCornerTangents.
Primitive withGeneratedTangents(const Primitive& p, int uvSet);

/// `p` with flat normals: every triangle gets three vertices of its own (all attributes copied)
/// whose normal is the face normal normalize(cross(p1 - p0, p2 - p0)) in the file's winding
/// (counter-clockwise front faces); (0, 0, 0) for a triangle with no area or non-finite positions.
/// Triangle order is unchanged.
Primitive withFlatNormals(const Primitive& p);

}  // namespace tessera::scene
