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

/* Every wedge's predictor inputs as one channel's pass found them: the
 * distinct decoded neighbours (wedge id and weight) it averaged, and
 * whether they were on its own side. The further channels of a file are
 * coded over the same wedges in the same order, so they see the same
 * decoded neighbours: their passes read the plan instead of walking every
 * star again (formats/erd.md 5.4: the same predictions, bit for bit). */
typedef struct erdp_pred_plan {
    uint32_t *start, *len; /* per wedge: its neighbours nb[start .. start+len) */
    uint8_t *side;         /* per wedge: 1 own side, 0 the all-faces fallback or none */
    uint32_t *nb, *wt;     /* neighbour wedges and their weights */
    size_t n, cap;
} erdp_pred_plan;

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
    erdp_pred_plan *plan; /* recorded by erdp_pred_wedge when not NULL */
} erdp_pred;

/* Arrays sized by the mesh's wedge count, allocated with `a`. */
erd_status erdp_pred_init(erdp_pred *p, const erd_mesh *mesh, uint32_t qmid,
                          const erd_allocator *a);
void erdp_pred_free(erdp_pred *p, const erd_allocator *a);
/* Prediction of wedge first+k of vertex v and its context class. */
erd_status erdp_pred_wedge(erdp_pred *p, const erd_allocator *a, uint32_t v, uint32_t first,
                           uint32_t k, uint32_t *pred, int *cls);
void erdp_pred_store(erdp_pred *p, uint32_t wedge, uint32_t q, int32_t residual);

/* An empty plan for the mesh's wedges (set p->plan to record into it). */
erd_status erdp_pred_plan_init(erdp_pred_plan *plan, const erd_mesh *mesh,
                               const erd_allocator *a);
void erdp_pred_plan_free(erdp_pred_plan *plan, const erd_allocator *a);
/* erdp_pred_wedge from a recorded plan: wedge first+k, p's own values. */
void erdp_pred_wedge_planned(const erdp_pred *p, const erdp_pred_plan *plan, uint32_t first,
                             uint32_t k, uint32_t *pred, int *cls);



#endif
