/*
 * Context modelling shared by the payload encoder and decoder: the model set,
 * the displacement ring of the polyline syntax, the occupancy contexts and
 * the wedge-value predictor. Everything here is normative (formats/erd.md);
 * encoder and decoder call the same code so they cannot drift apart.
 */
#ifndef ERDP_CODEC_CONTEXTS_H
#define ERDP_CODEC_CONTEXTS_H

#include "model/density_grid.h"
#include "codec/binarise.h"
#include "erd.h"

/* Classes of the polyline syntax. */
#define ERDP_RING_CLASSES 5 /* this length: 1, 2, 3..4, 5..8, 9+ */
/* Occupancy contexts: 8 window-count buckets x 5 nearest-distance classes x
 * 3 near-polyline classes (within 2, within 5, farther). */
#define ERDP_OCC_NEAR 3
#define ERDP_OCC_CTX (8 * 5 * ERDP_OCC_NEAR)
#define ERDP_OCC_RADIUS 12
#define ERDP_OCC_DIST 4   /* nearest-site search: columns x-4..x+4 */
/* Row lists kept: y-(R+1)..y, for the window (rows y-R..y-1 enter and leave
 * it through their lists) and the nearest-site search (rows y-4..y-1). */
#define ERDP_OCC_ROWS (ERDP_OCC_RADIUS + 2)
/* Wedge values: predictor activity classes (0: no predictor). */
#define ERDP_VAL_CLASSES 6
/* Channels after the first (formats/erd.md 5.4): classes of the same
 * wedge's residual in channel 0 (0, at most ERDP_CROSS_SMALL, larger). */
#define ERDP_CROSS_CLASSES 3
#define ERDP_MAX_CHANNELS 4
#define ERDP_CROSS_SMALL 2
/* Near-polyline marking: squares of radius 5 (ERDP_SITE_NEAR) and 2
 * (ERDP_SITE_NEAR1) around every segment point. */
#define ERDP_NEAR_RADIUS 5
#define ERDP_NEAR1_RADIUS 2

/* Map bits per lattice site. */
#define ERDP_SITE_OCC 1u
#define ERDP_SITE_NEAR 2u
#define ERDP_SITE_NEAR1 8u /* 4 is the encoder's own mark */
#define ERDP_SITE_PRED 16u /* chosen by the grid dither (points mode 1) */

/* Grid levels: predictor activity classes. */
#define ERDP_LEVEL_CLASSES 3

typedef struct erdp_models {
    erdp_eg vertices, step, polylines, start, segments;
    erdp_bit closed;
    erdp_eg length; /* one model set: no context measured helped (§5.2) */
    erdp_signed ring[2][ERDP_RING_CLASSES]; /* [first segment of chain][class] */
    erdp_bit occ[ERDP_OCC_CTX];
    erdp_eg grid_size, threshold, fix_count, fix_gap;
    erdp_signed level[ERDP_LEVEL_CLASSES];
    erdp_signed value[ERDP_VAL_CLASSES];
    /* channels 1..3: [channel - 1][cross class][activity class] */
    erdp_signed cvalue[ERDP_MAX_CHANNELS - 1][ERDP_CROSS_CLASSES][ERDP_VAL_CLASSES];
} erdp_models;

void erdp_models_init(erdp_models *m);

/* --- polylines ----------------------------------------------------- */

int erdp_ring_class(uint32_t len);
/* Ring position 0..8L-1 of a displacement with Chebyshev length L >= 1. */
uint32_t erdp_ring_index(int32_t dx, int32_t dy, uint32_t len);
/* Inverse of erdp_ring_index. */
void erdp_ring_point(uint32_t len, uint32_t r, int32_t *dx, int32_t *dy);
/* Predicted ring position at length len from the previous displacement
 * (pdx, pdy); (0, 0) (chain start) predicts (0, len), straight down: chains
 * start at their smallest raster rank, so they mostly leave downwards. */
uint32_t erdp_ring_predict(int32_t pdx, int32_t pdy, uint32_t len);
/* Signed offset of r from pred on a ring of n = 8L positions, in
 * [-(n/2 - 1), n/2], and its inverse. */
int32_t erdp_ring_offset(uint32_t r, uint32_t pred, uint32_t n);
uint32_t erdp_ring_apply(uint32_t pred, int32_t off, uint32_t n);

/* Mark the near-polyline square around the points of segment a -> b;
 * *budget (steps left) decreases by L + 1; marking stops for good once a
 * segment does not fit in the budget. */
void erdp_mark_near(uint8_t *map, uint32_t width, uint32_t height, int32_t ax, int32_t ay,
                    int32_t bx, int32_t by, uint64_t *budget);

/* --- occupancy ----------------------------------------------------- */

/* Raster scan state computing the occupancy context of each site. The
 * per-site steps are inline: they run for every lattice site. */
typedef struct erdp_occ_scan {
    const uint8_t *map, *row;
    uint32_t width, height;
    /* Per column x: occupied sites of rows y-R..y-1 in columns [x-R, x+R],
     * kept up to date by the sites entering and leaving the rows. */
    uint32_t *winrow;
    uint32_t *list[ERDP_OCC_ROWS]; /* occupied columns of rows y-R-1..y (by y mod ROWS) */
    uint32_t nlist[ERDP_OCC_ROWS];
    uint32_t *cur, *ncur;          /* the current row's list */
    uint8_t *rowmin;  /* distance class from the rows above, 1..ERDP_OCC_DIST+1 */
    uint32_t y, x;
    uint32_t rowc;    /* occupied sites in row y, columns [x-R, x-1] */
    int32_t lastx;    /* last occupied column of row y left of x */
} erdp_occ_scan;

/* work: caller-provided array of ERDP_OCC_WORK * width uint32_t. */
#define ERDP_OCC_WORK (2 + ERDP_OCC_ROWS)
void erdp_occ_begin(erdp_occ_scan *s, const uint8_t *map, uint32_t width, uint32_t height,
                    uint32_t *work);
/* Start row y (rows must be started in increasing order from 0). */
void erdp_occ_row(erdp_occ_scan *s, uint32_t y);

static const uint8_t erdp_win_bucket[12] = {0, 1, 2, 3, 4, 4, 5, 5, 6, 6, 6, 6};

/* Context of site (x, y) of the current row; sites of the row must be
 * visited in increasing x, every one of them, with erdp_occ_next after each
 * site's occupancy is final. */
static inline uint32_t erdp_occ_context(const erdp_occ_scan *s)
{
    uint32_t c = s->winrow[s->x] + s->rowc, best = s->rowmin[s->x];
    int32_t d = (int32_t)s->x - s->lastx;
    uint8_t site = s->row[s->x];
    if (d < (int32_t)best)
        best = (uint32_t)d;
    return ((c < 12 ? erdp_win_bucket[c] : 7u) * 5 + best - 1) * ERDP_OCC_NEAR +
           ((site & ERDP_SITE_NEAR1) ? 2u : (site & ERDP_SITE_NEAR) ? 1u : 0u);
}

static inline void erdp_occ_next(erdp_occ_scan *s)
{
    uint32_t x = s->x, o = s->row[x] & ERDP_SITE_OCC;
    if (o) {
        s->lastx = (int32_t)x;
        s->cur[(*s->ncur)++] = x;
    }
    s->rowc += o;
    if (x >= ERDP_OCC_RADIUS)
        s->rowc -= s->row[x - ERDP_OCC_RADIUS] & ERDP_SITE_OCC;
    s->x = x + 1;
}

/* --- grid levels (points mode 1) ------------------------------------ */

/* Prediction of level (cx, cy) of a grid gw cells wide from the cells
 * before it in raster order (median edge detector), and its class. */
uint32_t erdp_level_predict(const uint8_t *level, uint32_t gw, uint32_t cx, uint32_t cy,
                            int *cls);

/* --- shared by both sides ------------------------------------------ */

/* Distinct domain corners (1, 2 or 4); writes their raster ranks to r[]. */
uint32_t erdp_corners(uint32_t width, uint32_t height, uint32_t r[4]);
/* Near-polyline marking of every segment (pairs of raster ranks, in coded
 * order) with the format's step budget of 4 * width * height. */
void erdp_mark_near_all(uint8_t *map, uint32_t width, uint32_t height,
                        const uint32_t *seg_ranks, size_t nseg);
/* Quantiser: largest index and reconstruction for step s. */
uint32_t erdp_qmax(uint32_t bits, uint32_t step);

/* --- channels (formats/erd.md 2, 5.1, 5.4) -------------------------- */

/* The colour tag a channel count requires: 0 (grey, grey+alpha) or 1
 * (Y, Co, Cg). */
uint32_t erdp_colour_tag(uint32_t channels);
/* The step group of channel c of a `channels`-channel file: 0 luma/grey,
 * 1 chroma (Co, Cg), 2 alpha. */
uint32_t erdp_channel_group(uint32_t channels, uint32_t c);
/* Cross class of a channel-0 residual: it selects the models of the same
 * wedge in every later channel. */
static inline uint8_t erdp_cross_class(int32_t res)
{
    uint32_t a = (uint32_t)(res < 0 ? -(int64_t)res : res);
    return (uint8_t)(a == 0 ? 0 : a <= ERDP_CROSS_SMALL ? 1 : 2);
}

#endif
