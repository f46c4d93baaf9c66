/* Private parts of the generator shared with the tests. */
#ifndef ERDP_GENERATE_IMPL_H
#define ERDP_GENERATE_IMPL_H

#include "analysis/polylines.h"
#include "generate/options.h"

/* The edge-detector parameters erd_generate() uses for this configuration
 * and bit depth. */
void erdp_generate_edge_params(const erdp_gen_config *c, uint32_t bits, erdp_edge_params *ep);

/* The wedge-value method of a generation method. */
erd_wedge_method erdp_generate_wedge_method(erd_generate_method m);

#endif
