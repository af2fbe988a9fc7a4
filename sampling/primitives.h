#pragma once
// Closed (watertight, outward-oriented) primitive meshes in µm, centred on the
// origin in the specimen's own frame. "segments" is the number of polygon sides
// around a tube's circumference; more segments, finer mesh.
#include <array>
#include <functional>
#include <vector>

#include "sampling/mesh.h"

namespace fluorosim {

// Ellipsoid with semi-axes radiiUm along x, y, z: an icosphere of the given level scaled per axis.
Mesh makeEllipsoid(const Vec3& radiiUm, int level);

// Box of the given edge lengths (µm), each face split into segments × segments squares.
Mesh makeBox(const Vec3& sizeUm, int segments);

// Straight tube along x from -lengthUm/2 to +lengthUm/2: a solid cylinder (innerRadiusUm 0) or a
// hollow one; uncapped tubes are open surfaces (not watertight).
Mesh makeTube(double radiusUm, double lengthUm, double innerRadiusUm, bool capped, int segments);

// Tube of radius radiusUm swept along a polyline (mitred joints, parallel-transported frame),
// with flat caps. Consecutive duplicate points are dropped; needs two distinct points and no
// U-turn (angle between successive segments < 179°). Throws std::invalid_argument otherwise.
Mesh makeSweptTube(const std::vector<Vec3>& centrelineUm, double radiusUm, int segments);

// Centripetal Catmull-Rom spline through the points, samplesPerSpan points per span (ends included).
std::vector<Vec3> catmullRomSpline(const std::vector<Vec3>& pointsUm, int samplesPerSpan);

// Helix about the z axis centred on the origin: turns coils of radius helixRadiusUm and pitch pitchUm,
// swept with a tube of radius radiusUm; samplesPerTurn centreline points per coil.
std::vector<Vec3> helixCentreline(double helixRadiusUm, double pitchUm, double turns, int samplesPerTurn);

// Torus about the z axis in the xy-plane.
Mesh makeTorus(double majorRadiusUm, double minorRadiusUm, int segments);

// Capsule (cylinder with hemispherical ends) whose centre line runs from a to b; ringStepUm > 0 cuts its
// cylinder into rings at most that far apart (the same surface in short facets; 0: one facet along it).
Mesh makeCapsule(const Vec3& aUm, const Vec3& bUm, double radiusUm, int segments, double ringStepUm = 0);

// How the two fibres of makeFiberPair lie. Crossing: two straight capsule fibres of centre-line length
// lengthUm crossing at angleDeg in plan view (directions ±angle/2 from x), one above the other along z with a
// gap of 2% of the radius between their surfaces. Adjacent (the paper's figure 6): a fibre along x from
// (-lengthUm, 0, 0) to (lengthUm, 0, 0) in the plane z = 0, and a second fibre of lengthUm that starts over
// the origin lying on it (its axis at z = 2.02 radiusUm: a gap of 2% of the radius) and leaves at angleDeg from
// +x towards +y, so that seen from above the pair is the Y of makeFiberBranch's through layout.
enum class FiberArrangement { Crossing, Adjacent };
Mesh makeFiberPair(double radiusUm, double lengthUm, double angleDeg, int segments,
                   FiberArrangement arrangement = FiberArrangement::Crossing);

// How the arms of makeFiberBranch leave the junction. Symmetric: two branches of lengthUm at ±angleDeg/2 from
// +x. Through: the stem runs on straight through the junction to (lengthUm, 0, 0) and one branch of lengthUm
// leaves at angleDeg from +x towards +y (the paper's figure 6).
enum class BranchLayout { Symmetric, Through };

// The centre-line segments of a fibre Y: the stem from (-lengthUm, 0, 0) to the origin, then the two arms.
std::vector<std::array<Vec3, 2>> fiberBranchSegments(double lengthUm, double angleDeg, BranchLayout layout);

// One continuous Y-branching fibre as a single closed surface: the segments of fiberBranchSegments, all
// capsules of radius radiusUm, and a junction ball of junctionRadiusUm at the origin (none below radiusUm:
// the default, the union of the capsules alone), fused (union) and meshed by marching tetrahedra with cell
// size 2π·radius/segments.
Mesh makeFiberBranch(double radiusUm, double lengthUm, double angleDeg, int segments,
                     BranchLayout layout = BranchLayout::Symmetric, double junctionRadiusUm = 0);

// Closed surface {p : sdf(p) = 0} (negative inside) inside the box lo..hi by marching tetrahedra on a
// cubic grid of cell cellUm (Kuhn split of each cube into 6 tetrahedra). sdf must be positive on the box.
Mesh marchingTetrahedra(const std::function<double(const Vec3&)>& sdf, const Vec3& loUm, const Vec3& hiUm,
                        double cellUm);

// Distance from p to the segment ab (µm).
double segmentDistance(const Vec3& p, const Vec3& a, const Vec3& b);

}  // namespace fluorosim
