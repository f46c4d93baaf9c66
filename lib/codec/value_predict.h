/*
 * The wedge-value predictor shared by the payload encoder and decoder: the
 * inverse-distance-weighted mean of the already-coded values that the faces
 * of a wedge see at their other corners (so never across a constrained
 * edge), with the context class and fallbacks of formats/erd.md, "Wedge
 * values".
 */
#ifndef ERDP_CODEC_VALUE_PREDICT_H
#define ERDP_CODEC_VALUE_PREDICT_H

#include "erd.h"

/* --- wedge values -------------------------------------------------- */

typedef struct erdp_pred {
    const erd_mesh *mesh;
    uint32_t *fw;        /* per star face: wedges seen at v and the next two corners, edge bits */
    uint32_t star_cap;   /* capacity of fw (faces) */
    uint32_t cached;     /* vertex whose star is loaded, or ERD_NONE */
    uint32_t count;      /* faces in the loaded star */
    uint32_t *stamp;     /* per wedge: last wedge that counted it, +1 */
    uint8_t *done;       /* per wedge: value known */
    uint16_t *q;         /* per wedge: quantised value */
    uint16_t *mag;       /* per wedge: |residual| (saturated) */
    uint32_t last;       /* last decoded value */
} erdp_pred;

/* Arrays sized by the mesh's wedge count, allocated with `a`. */
erd_status erdp_pred_init(erdp_pred *p, const erd_mesh *mesh, uint32_t qmid,
                          const erd_allocator *a);
void erdp_pred_free(erdp_pred *p, const erd_allocator *a);
/* Prediction of wedge first+k of vertex v and its context class. */
erd_status erdp_pred_wedge(erdp_pred *p, const erd_allocator *a, uint32_t v, uint32_t first,
                           uint32_t k, uint32_t *pred, int *cls);
void erdp_pred_store(erdp_pred *p, uint32_t wedge, uint32_t q, int32_t residual);



#endif
