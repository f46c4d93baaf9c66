/*
 * point_selection 3 (the codec's default, generate.h): generate the mesh
 * both ways, error diffusion (with its grid, cheap to store) and greedy
 * insertion (better per vertex, but every point costs an occupancy-map
 * symbol), encode both, and keep the one that is better per byte.
 *
 * Both have N vertices, so they are points of two rate-distortion curves at
 * different rates. When one is both smaller and better it wins; otherwise
 * error diffusion is run a second time with N scaled by the ratio of the
 * two files' sizes, and its PSNR at the greedy file's size, interpolated in
 * log bytes between its two files, decides. A fixed slope (2 dB per
 * doubling, the mean of the tuning images' curves) chose wrongly for camera
 * and barbara (BD-PSNR +0.05 / +0.01 dB against +0.28 / +0.16 with a slope
 * of 1) and a smaller one for man and boat (-0.47 / -0.36).
 */
#include <math.h>
#include <string.h>

#include "generate/choose.h"


/* Generate with point_selection `ps` and `n` points (0: as `use` says);
 * *bytes and *psnr of its file. */
static erd_status one(const erd_image *image, const erd_generate_options *use, int ps,
                      uint32_t n, erd_mesh **mesh, erd_generate_report *rep, size_t *bytes,
                      double *psnr, erd_error *err)
{
    erd_generate_options o = *use;
    erd_buffer b;
    erd_status st;
    o.point_selection = ps;
    if (n != 0)
        o.points = n;
    erd_generate_report_init(rep);
    st = erd_generate_with_report(image, &o, mesh, rep, err);
    if (st != ERD_OK)
        return st;
    st = erd_buffer_init(&b, NULL);
    if (st == ERD_OK)
        st = erd_encode(*mesh, NULL, &b, err);
    if (st == ERD_OK) {
        *bytes = b.size;
        st = erd_mesh_psnr(*mesh, image, psnr);
    }
    erd_buffer_free(&b);
    if (st != ERD_OK) {
        erd_mesh_destroy(*mesh);
        *mesh = NULL;
    }
    return st;
}

/* 1 when greedy (bg, pg) beats error diffusion (be, pe) per byte. */
static erd_status greedy_wins(const erd_image *image, const erd_generate_options *use,
                              uint32_t n, size_t be, double pe, size_t bg, double pg, int *wins,
                              erd_error *err)
{
    uint32_t npix = erd_image_width(image) * erd_image_height(image), n2;
    erd_mesh *m2 = NULL;
    erd_generate_report r2;
    size_t b2 = 0;
    double p2 = 0.0, scaled, at;
    erd_status st;
    if (isinf(pg) || isinf(pe) || pg == pe || bg == be) {
        *wins = isinf(pg) ? !isinf(pe) || bg < be : pg > pe && bg <= be;
        return ERD_OK;
    }
    if ((bg < be) == (pg > pe)) { /* one dominates */
        *wins = pg > pe;
        return ERD_OK;
    }
    scaled = floor((double)n * (double)bg / (double)be + 0.5);
    n2 = scaled < 4.0 ? 4u : scaled > (double)npix ? npix : (uint32_t)scaled;
    st = n2 == n ? ERD_OK : one(image, use, 1, n2, &m2, &r2, &b2, &p2, err);
    erd_mesh_destroy(m2);
    if (st != ERD_OK)
        return st;
    if (n2 == n || b2 == be || isinf(p2)) {
        *wins = 0;
        return ERD_OK;
    }
    at = pe + (p2 - pe) * log((double)bg / (double)be) / log((double)b2 / (double)be);
    *wins = pg > at;
    return ERD_OK;
}

erd_status erdp_generate_by_bytes(const erd_image *image, const erd_generate_options *use,
                                  uint32_t n, erd_mesh **out, erd_generate_report *report,
                                  erd_error *err)
{
    erd_mesh *me = NULL, *mg = NULL;
    erd_generate_report re, rg;
    size_t be = 0, bg = 0;
    double pe = 0.0, pg = 0.0;
    int wins = 0;
    erd_status st = one(image, use, 1, 0, &me, &re, &be, &pe, err);
    if (st == ERD_OK)
        st = one(image, use, 2, 0, &mg, &rg, &bg, &pg, err);
    if (st == ERD_OK)
        st = greedy_wins(image, use, n, be, pe, bg, pg, &wins, err);
    if (st != ERD_OK) {
        erd_mesh_destroy(me);
        erd_mesh_destroy(mg);
        return st;
    }
    if (wins) {
        erd_mesh_destroy(me);
        *out = mg;
        *report = rg;
    } else {
        erd_mesh_destroy(mg);
        *out = me;
        *report = re;
    }
    return ERD_OK;
}
