#pragma once
// Vertex normals of meshes and point clouds: area-weighted face normals, or PCA of the nearest
// neighbours oriented towards the free space a sensor looked from.

#include <cstdint>
#include <vector>

#include "utto/core/knn.hpp"
#include "utto/core/types.hpp"

namespace utto::core {

/// How unoriented (PCA) normals of a point cloud get their sign. A scan is seen from inside the
/// room, so the side of a surface a sensor saw is the side with free space in front of it: along
/// each normal, both ways, a ray marches through an occupancy grid of the points until it meets
/// another surface, enters space enclosed away from the room's air (the largest connected empty
/// region: the inside of a closed cabinet is not where a sensor was) or leaves the scene's box.
/// Leaving through the top counts as free (scans rarely see a ceiling); leaving through the sides
/// or the bottom counts as blocked where it left (the outside of a wall). The longer run wins,
/// weighted by how much longer it is, and the weighted votes are averaged over the k-NN graph for a
/// few rounds so that surfaces whose two sides are both close to something (a sofa back against a
/// wall) follow their decided neighbours. The vertical axis is z, as everywhere in utto.
struct NormalOrientationOptions {
    double voxel = 0.0;    ///< occupancy cell (m); 0 = 2.5 x the median neighbour spacing, >= 2 cm
    double max_run = 3.0;  ///< metres a ray marches before the side counts as free
    int smoothing_rounds = 8;  ///< rounds of neighbour averaging of the votes
    void Validate() const;
};

/// What the orientation did, for run records and tests.
struct NormalOrientationReport {
    double voxel = 0.0;     ///< the occupancy cell used (m)
    int64_t undecided = 0;  ///< points whose smoothed vote was 0 (oriented with n_z >= 0)
    int64_t overruled = 0;  ///< points whose own ray vote the smoothing reversed
};

/// Flips the rows of `normals` (unit, sign arbitrary) so that each points to the free side of its
/// surface (see NormalOrientationOptions). `neighbours` are k-NN lists of `positions` (index -1 for
/// none), used for the smoothing; `spacing` is the median neighbour distance.
NormalOrientationReport OrientNormalsTowardsFreeSpace(const Points3f& positions,
                                                      const std::vector<int32_t>& neighbours, int k,
                                                      double spacing, Points3f* normals,
                                                      const NormalOrientationOptions& options);

/// Unit vertex normals: area-weighted face normals when faces exist (oriented as the faces are
/// wound); else PCA of the k nearest neighbours, oriented towards free space
/// (OrientNormalsTowardsFreeSpace with `orientation`). `*oriented` is true in both cases; it is
/// false only when `orientation` is null and the PCA signs are left arbitrary.
Points3f EstimateNormals(const Points3f& positions, const Faces3i& faces, int k, bool* oriented,
                         const NormalOrientationOptions* orientation,
                         NormalOrientationReport* report = nullptr);

/// Unit PCA normals of every point and its neighbours in `knn` (KnnSelf of these positions), signs
/// arbitrary, (0, 0, 1) where the fit has no direction: EstimateNormals without faces or
/// orientation, from lists the caller already has.
Points3f PcaNormals(const Points3f& positions, const KnnLists& knn);

/// EstimateNormals with the default orientation.
Points3f EstimateNormals(const Points3f& positions, const Faces3i& faces, int k, bool* oriented);

}  // namespace utto::core
