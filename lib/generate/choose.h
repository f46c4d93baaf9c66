/*
 * point_selection 3: the better per byte of error diffusion and greedy
 * insertion (choose.c).
 */
#ifndef ERDP_GENERATE_CHOOSE_H
#define ERDP_GENERATE_CHOOSE_H

#include "erd.h"

/* erd_generate_with_report with `use` (validated; n the target size it
 * gives), point_selection 1 and 2, and if need be 1 again at another size;
 * *out and *report (a full erd_generate_report) receive the mesh that is
 * better per byte once encoded. */
erd_status erdp_generate_by_bytes(const erd_image *image, const erd_generate_options *use,
                                  uint32_t n, erd_mesh **out, erd_generate_report *report,
                                  erd_error *err);

#endif
