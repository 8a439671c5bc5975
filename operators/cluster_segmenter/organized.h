// Segmentation of touching objects on the organized depth grid (issue #13), beside the paper's
// Euclidean clustering (2.1.5), which joins whatever touches.
//
// The sensor gives an image, so neighbourhoods are pixels, not a k-d tree:
//  1. Surface normals from the image grid: the points are averaged over a window whose size in
//     pixels follows the depth (a fixed size in metres, `normal_scale_m`, through the focal
//     length), with integral images, so the cost per pixel is constant; the normal is the cross
//     product of the smoothed points' central differences (what PCL's AVERAGE_3D_GRADIENT
//     integral-image normals do; written here for the crop window, with the depth-dependent window
//     and a discontinuity guard, in one pass that also serves step 2).
//  2. Boundaries: (a) a depth jump between neighbouring pixels larger than the sensor's noise at
//     that depth (`jump_abs_m + jump_rel · z²`), and (b) a concave crease: two pixels on either
//     side whose normals differ by more than `concave_deg` and face each other, (n_a − n_b)·(p_a −
//     p_b) < 0, the convexity criterion of LCCP (Stein et al., CVPR 2014) applied between pixels
//     instead of between supervoxels. Convex edges (the edges of one box, a cylinder's rim) never
//     separate; the crease where a can stands against a box, or a box on another box, always does;
//     an occluding object's silhouette seen against what is behind it is concave too. (c) A fold:
//     the normals on either side more than `fold_deg` apart, convex or not, where a thin wall turns
//     back (a cup's rim): mOSD labels the inside and the outside of a container as two parts, and
//     a robot that shows "the cup" needs the outside, which the fold keeps whole. LCCP has no such
//     cue (a rim is convex); a box's edges (90°) stay well below it.
//     Where the sampling is coarse (the normals' window is `coarse_px` pixels or fewer: a Kinect
//     v2 beyond about 1.1 m), the normals blend neighbouring objects, so (d) a valley cue from the
//     inverse depth w = 1/z, which is linear on any plane: w(a) + w(b) - 2 w(x) > 0 where x lies
//     behind the chord a-b (a concave meeting, or one surface in front of another), counted when
//     it exceeds three deviations of the noise (`noise_m`, divided by sqrt(frames) where frames
//     were averaged) and the bend across the surface exceeds `concave_deg`; the normals' own test
//     is skipped where their noise reaches concave_deg; crease lines run on `extend_px` past their
//     ends (two touching cans' tops are one flat strip of a row or two).
//  3. Connected regions of the pixels that are no boundary and have a normal (a pixel at a
//     silhouette has none, and it must not bridge two objects), four-connected across continuous
//     depth.
//  4. The boundary pixels (and regions too small to be an object) are given back by seeded region
//     growing (Adams & Bischof 1994): the pixel that continues a region's surface best (the depth
//     its last two pixels predict) is taken first, so that an object keeps its edges and a strip
//     of box beside a can goes to the box, not across the step to the can; on coarse grids a
//     region grows out of a crease only along it. The same growth takes in the pixels just above
//     the floor whose normal is not the floor's (an object's foot), which the height threshold
//     alone would lose.
// Why not PCL's parts: OrganizedConnectedComponentSegmentation with an edge-aware comparator needs
// PCL's point types and normals filled for the whole image (IntegralImageNormalEstimation works on
// the whole organized cloud), and supervoxels + LCCP build an adjacency graph of the whole cloud;
// this pass works on the crop window only and does the normals, the boundaries and the regions in
// a few linear sweeps, with a depth-scaled window and the fold cue. Scored beside it on mOSD's
// development scenes (`deixis segment-score --method all`, results.md), PCL's supervoxels + LCCP
// find 44 of the 51 parts with 9 extra clusters, this method 47 with 1; bench/segmentation_bench
// has deixis's step beside a PCL baseline that does the same work the paper's way.
//
// Coordinates: camera space as in geometry.h (metres, y up, z forward).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "operators/geometry/geometry.h"

namespace deixis::seg {

struct OrganizedOptions {
  float focal_px = 525;  // the sensor's focal length, pixels (525: Kinect v1; 365: Kinect v2)
  float normal_scale_m = 0.010f;  // half-width of the smoothing window, metres at the pixel's depth
  float crease_scale_m =
      0.008f;                 // the two pixels compared across a crease are this far on either side
  int max_window_px = 8;      // the windows' half-widths are clamped to [1, this]
  float concave_deg = 25;     // a concave crease sharper than this separates two regions
  float fold_deg = 130;       // so does any edge, convex too, where the surface turns more than
                              //   this: a rim where the outside of a cup or bowl meets its inside
  float jump_abs_m = 0.006f;  // neighbours farther apart in depth than jump_abs + jump_rel·z²
  float jump_rel = 0.012f;    //   are on two sides of an edge (Kinect depth noise grows as z²)
  int coarse_px = 3;          // normal windows this narrow (pixels) or less: coarse sampling, where
                              //   the valley cue and the creases' continuation apply (organized.cc)
  int extend_px = 2;          // a crease line runs on this many pixels past its ends (coarse only)
  float noise_m = 0.0015f;    // the depth noise (one standard deviation) at 1 m; it grows as z²
  float valley_sigmas = 3;    // a valley must be this many noise deviations deep to count
  const uint8_t* frames = nullptr;  // per grid pixel, how many frames were averaged into it
                                    //   (DepthAverage): its noise is noise_m / sqrt(that); null: 1
  float min_height_m = 0.015f;  // closer to the floor than this: floor (unless the normal says not)
  float foot_normal_deg = 50;   // a pixel near the floor whose normal is this far from the floor's
                                //   belongs to the object it touches
  float min_region_m2 = 4e-4f;  // regions smaller than this (4 cm², as the sensor sees them) are
  int min_region_px = 40;       //   or with fewer pixels than this (noise) are absorbed by their
                                //   neighbours: fragments, not objects
  int min_points = 50, max_points = 10'000'000;  // clusters kept
  std::optional<Eigen::Vector3f> target;         // only pixels within radius_m of it
  float radius_m = 0.55f;
};

// Reused buffers; a segmenter keeps one so that Process allocates nothing in steady state.
struct OrganizedScratch {
  std::vector<double> integral, inverse;
  std::vector<float> area;  // (x, y, z, count) per pixel of the window, summed
  std::vector<Eigen::Vector3f> normal;
  std::vector<uint8_t> state;  // per window pixel: see organized.cc
  std::vector<int> label, parent, queue, size;
  struct Step {  // region growing: take `pixel` into `label` across a depth step of `cost` metres
    float cost;
    int pixel, label;
    bool operator<(const Step& o) const {
      return cost > o.cost;
    }  // std heaps keep the largest on top
  };
  std::vector<Step> heap;
  std::vector<uint8_t> frames;                // DetectObjects: the crop window's frame counts
  int u0 = 0, v0 = 0, width = 0, height = 0;  // the window of the last call, in the grid
};

// `grid` is row major, width x height, NaN (or z <= 0) where there is no measurement; `floor` the
// known plane. Clusters are indices into `grid`, each sorted ascending, the largest first.
void OrganizedClusters(const Eigen::Vector3f* grid, int width, int height, const Plane& floor,
                       const OrganizedOptions& opt, OrganizedScratch* scratch,
                       std::vector<std::vector<int>>* clusters);

}  // namespace deixis::seg
