// The boundary layers that the seam's contacts are searched in, YADE-independent.
//
// A disk a of the left layer touches the image b - P e_x of a disk b of the right layer only where both
// lie near the seam: a near the left side, b near the right side. The layers are therefore grown around
// seeds near the sides, not around the whole boundary ring: the seeds are the two sides and the disks of
// the ring (the contour, the disks it excluded, detached ones next to it) within `reach` of a side disk or
// of a side disk's image at +-P. The left layer is every candidate within `depth` of a seed or of a seed's
// image at -P, plus its own side and the left disks of the pairs that touch now; the right layer the same
// with the images at +P. With depth 0 the layers are the sides themselves.
#pragma once

#include <cstdint>
#include <vector>

namespace wpbc {

struct LayerPoint {
	std::int64_t id = 0;     // the disk's identity (body id)
	double       x = 0, y = 0; // centre [m]
};

struct LayerSpec {
	double period = 0; // horizontal period P of the images [m] (0: no images, as before the period is known)
	double depth  = 0; // a layer holds the candidates within depth of a seed [m]; 0: the sides only
	double reach  = 0; // a ring disk is a seed when within reach of a side disk or its image [m]
};

// Builds both layers (ids in ascending order). `candidates`: the disks that may join a layer; `left` and
// `right`: the sides, always in their own layer; `ring`: the other boundary disks that may seed;
// `keptLeft`/`keptRight`: the disks of the pairs touching now, kept in their layer. Throws
// std::invalid_argument for a negative or non-finite depth, reach or period, or a non-finite position.
void seamLayers(const std::vector<LayerPoint>& candidates, const std::vector<LayerPoint>& left, const std::vector<LayerPoint>& right,
                const std::vector<LayerPoint>& ring, const std::vector<std::int64_t>& keptLeft, const std::vector<std::int64_t>& keptRight,
                const LayerSpec& spec, std::vector<std::int64_t>& leftLayer, std::vector<std::int64_t>& rightLayer);

} // namespace wpbc
