/*
 * liberd — exact, canonical constrained Delaunay triangulation (CDT) of
 * points of the integer lattice [0, W-1] x [0, H-1].
 *
 * Invariants after every successful call (see formats/cdt.md, "Canonical
 * triangulation"):
 *  - the four domain corners (0,0), (W-1,0), (W-1,H-1), (0,H-1) are vertices
 *    0, 1, 2, 3 (when W, H >= 2) and the hull is the domain rectangle;
 *  - the triangulation is the unique CDT of its vertices and constrained
 *    edges under CGAL's symbolic perturbation of incircle ties, so it does not
 *    depend on the order in which points and constraints were inserted;
 *  - every triangle (a, b, c) has orient(a, b, c) > 0 with
 *    orient(a,b,c) = (b.x-a.x)(c.y-a.y) - (b.y-a.y)(c.x-a.x).
 *
 * Degenerate domains (W == 1 or H == 1) have no triangles: the vertices are
 * the distinct corners first (1 for 1 x 1, else 2: the two ends) and then the
 * inserted points, all on one line; constraints there give ERD_E_UNSUPPORTED.
 * Consumers treat such a domain as a 1-D sequence of vertices sorted along
 * the line.
 *
 * Limits: up to about 357 million vertices (715 million triangles; half-edge
 * ids use 31 bits); beyond that insertions return ERD_E_LIMIT.
 *
 * Memory: 24 bytes per triangle, 8 per vertex, a bucket grid of at most 2
 * bytes per vertex: about 57 bytes per vertex (see erd_cdt_memory_bytes);
 * bulk insertion peaks about 4 bytes per point higher. Growth is by 1/4 per
 * step; erd_cdt_reserve() avoids the slack.
 *
 * Threads: no global state. Calls that take a const handle never write it,
 * so any number of threads may read one triangulation at once; a call that
 * takes a non-const handle needs it to itself. erd_cdt_last_error() reports
 * the last failure of a non-const call.
 *
 * Ids: vertex ids are dense (0..vertex_count-1) and never change. Triangle
 * ids are dense (0..triangle_count-1) but any mutating call may renumber
 * them. Edge i of a triangle runs from v[i] to v[(i+1)%3]; half-edge id
 * 3*t + i names it.
 */
#ifndef ERD_CDT_H
#define ERD_CDT_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct erd_cdt erd_cdt;

/** "No such element": no neighbour across a hull edge, no hint, etc. */
#define ERD_NONE UINT32_MAX

/**
 * Create the triangulation of the W x H domain: the four corners and two
 * triangles. @param width, height 1..65535. ERD_OK, ERD_E_INVALID_ARG,
 * ERD_E_NOMEM.
 */
ERD_API erd_status erd_cdt_create(uint32_t width, uint32_t height,
                                  const erd_allocator *alloc, erd_cdt **out);

/** Free a triangulation. NULL is a no-op. */
ERD_API void erd_cdt_destroy(erd_cdt *cdt);

/** Deep copy. */
ERD_API erd_status erd_cdt_clone(const erd_cdt *cdt, erd_cdt **out);

/** Detail message of the last failed call on this handle ("" if none). */
ERD_API const char *erd_cdt_last_error(const erd_cdt *cdt);

/** Reserve room for `vertices` vertices in total, so that later insertions
 *  do not reallocate. Optional. */
ERD_API erd_status erd_cdt_reserve(erd_cdt *cdt, uint32_t vertices);

/**
 * Insert the lattice point (x, y).
 * @param hint a triangle id near the point, or ERD_NONE (a bucket grid is
 *        then used to start the walk; an id >= triangle_count is ignored,
 *        and the grid is also used when its vertex is nearer than the hint)
 * @param vertex receives the vertex id (may be NULL)
 * @return ERD_OK for a new vertex; ERD_DUPLICATE (informational) when a
 *         vertex already sits there, its id returned; ERD_E_OUT_OF_DOMAIN;
 *         ERD_E_NOMEM. A point on a constrained edge splits it and both
 *         halves stay constrained.
 */
ERD_API erd_status erd_cdt_insert_point(erd_cdt *cdt, int32_t x, int32_t y,
                                        uint32_t hint, uint32_t *vertex);

/**
 * Insert n points given as xy[2*i], xy[2*i+1] in a spatially coherent order
 * (Hilbert curve with BRIO rounds); the result is the same as inserting them
 * one by one in the given order, vertex ids included: new vertices are
 * numbered by their first occurrence in xy. ids[i] (optional) receives the
 * vertex id of point i, duplicates included. The call is atomic: on error (a
 * point out of the domain, no memory, ERD_E_LIMIT) nothing is inserted.
 */
ERD_API erd_status erd_cdt_insert_points(erd_cdt *cdt, size_t n,
                                         const int32_t *xy, uint32_t *ids);

/**
 * Insert the constrained segment between vertices v0 and v1. The segment is
 * split at every vertex lying on it; overlap with existing constrained edges
 * is fine, and so is meeting another constraint at a vertex. @return ERD_OK
 * (also when it was already constrained); ERD_E_INVALID_ARG (bad id or
 * v0 == v1: zero length); ERD_E_CROSSING if it properly crosses a
 * constrained edge (the whole chain is checked first: the triangulation is
 * then unchanged); ERD_E_UNSUPPORTED in a 1-D domain; ERD_E_NOMEM (also
 * unchanged).
 */
ERD_API erd_status erd_cdt_insert_constraint(erd_cdt *cdt, uint32_t v0,
                                             uint32_t v1);

/**
 * Find the triangle containing (x, y): the one whose closed region holds the
 * point (on an edge or vertex, any incident triangle). @param hint a
 * triangle id or ERD_NONE. ERD_OK, ERD_E_OUT_OF_DOMAIN, ERD_E_UNSUPPORTED
 * (1-D domain: no triangles).
 */
ERD_API erd_status erd_cdt_locate(const erd_cdt *cdt, int32_t x, int32_t y,
                                  uint32_t hint, uint32_t *triangle);

/** Vertex id at (x, y), or ERD_NONE. */
ERD_API uint32_t erd_cdt_find_vertex(const erd_cdt *cdt, int32_t x, int32_t y);

/** Domain width and height, vertex count and triangle count; 0 if NULL. */
ERD_API uint32_t erd_cdt_width(const erd_cdt *cdt);
ERD_API uint32_t erd_cdt_height(const erd_cdt *cdt);
ERD_API uint32_t erd_cdt_vertex_count(const erd_cdt *cdt);
ERD_API uint32_t erd_cdt_triangle_count(const erd_cdt *cdt);
/** Number of constrained edges (each counted once, not per half-edge). */
ERD_API uint32_t erd_cdt_constrained_edge_count(const erd_cdt *cdt);

/** Bytes of memory the structure holds now (arrays at their capacity, the
 *  bucket grid and scratch), for budgeting; 0 for NULL. */
ERD_API size_t erd_cdt_memory_bytes(const erd_cdt *cdt);

/** Coordinates of vertex v. ERD_OK or ERD_E_INVALID_ARG. */
ERD_API erd_status erd_cdt_vertex(const erd_cdt *cdt, uint32_t v, int32_t *x,
                                  int32_t *y);

/** Some triangle incident to vertex v, in O(1): a cheap walk hint for the
 *  next insertion near v. ERD_NONE for a bad id or a 1-D domain. */
ERD_API uint32_t erd_cdt_vertex_triangle(const erd_cdt *cdt, uint32_t v);

/**
 * Triangle t: vertices v[3] (orient > 0), neighbours nbr[i] across edge i
 * (ERD_NONE on the hull), and `constrained` bit i set when edge i is
 * constrained. Any output pointer may be NULL.
 */
ERD_API erd_status erd_cdt_triangle(const erd_cdt *cdt, uint32_t t,
                                    uint32_t v[3], uint32_t nbr[3],
                                    uint8_t *constrained);

/**
 * The star of vertex v as the half-edges 3*t+i with triangle t's v[i] == v,
 * in counter-clockwise order (the positive orient sense: each next triangle
 * is across the edge (v, v[(i+2)%3]) of the previous). For a hull vertex the
 * list starts with the triangle whose edge leaving v lies on the hull, so the
 * fan is contiguous. Writes at most `cap` ids; *count receives the star size
 * (ERD_E_BUFFER_TOO_SMALL if cap < *count).
 */
ERD_API erd_status erd_cdt_vertex_star(const erd_cdt *cdt, uint32_t v,
                                       uint32_t *halfedges, uint32_t cap,
                                       uint32_t *count);

/**
 * The constrained edges as vertex-id pairs (lower id first), sorted by the
 * pair. Writes at most `cap` pairs (2*cap ids); *count receives the number
 * of edges (ERD_E_BUFFER_TOO_SMALL if cap < *count).
 */
ERD_API erd_status erd_cdt_constrained_edges(const erd_cdt *cdt, uint32_t *pairs,
                                             uint32_t cap, uint32_t *count);

/**
 * Check every invariant: twin symmetry, orientation, the tiling of the
 * rectangle (area), counts (T = 2n - h - 2), corner vertices, one outgoing
 * half-edge per vertex, star consistency, constraint flags on both sides and
 * their count, coverage of every inserted multi-edge constraint by
 * collinear constrained edges, the bucket grid, and the perturbed Delaunay
 * condition (from both sides) on every unconstrained interior edge.
 * ERD_OK or ERD_E_INTERNAL with the reason in `err` (optional; the handle
 * is not written, so threads may validate a shared triangulation).
 * O(n). Meant for tests and debugging.
 */
ERD_API erd_status erd_cdt_validate(const erd_cdt *cdt, erd_error *err);

#ifdef __cplusplus
}
#endif

#endif /* ERD_CDT_H */
