/* Rate-distortion rounding of one channel's wedge values: the values a fit
 * put on the grid, moved towards what the file's predictor expects where
 * the squared error that costs is worth the bits it saves. */
#ifndef ERDP_GENERATE_VALUE_RDO_H
#define ERDP_GENERATE_VALUE_RDO_H

#include "util/util.h"

/* Channels c0 .. c1-1 of mesh (values on the grid of `step`), each against
 * its plane of samples (W*H, channel c at planes + c * W*H): in the file's
 * coding order (vertices by raster rank, wedges by number), each value
 * takes the candidate among its own, the prediction and the grid point
 * next to its own towards it, of least SE + lambda * step^2 * R, R a bit
 * count of the residual. The values stay on the grid; lambda 0 changes
 * nothing. ERD_OK, ERD_E_NOMEM. */
erd_status erdp_values_rdo(erd_mesh *mesh, uint32_t c0, uint32_t c1, const uint16_t *planes,
                           uint32_t step, double lambda, const erd_allocator *a);

#endif
