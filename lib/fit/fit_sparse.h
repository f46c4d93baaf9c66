/* Sparse normal equations of the joint least squares (docs/algorithms.md
 * 8.5, 8.7): the CSR pattern of the wedge adjacency graph (wedges sharing a
 * face) and a Jacobi-preconditioned conjugate-gradient solver restricted to
 * the free unknowns. */
#ifndef ERDP_FIT_SPARSE_H
#define ERDP_FIT_SPARSE_H

#include "model/mesh_impl.h"

typedef struct erdp_wedge_graph {
    uint32_t n;          /* rows = wedges */
    uint32_t *row;       /* n + 1 */
    uint32_t *col;       /* row[n] column ids, sorted within a row */
    uint32_t *diag;      /* n: slot of (k, k), UINT32_MAX for a wedge without faces */
} erdp_wedge_graph;

/* Build the pattern for the mesh's faces. */
erd_status erdp_wedge_graph_build(const erd_mesh *mesh, const erd_allocator *a,
                                  erdp_wedge_graph **out);
/* The slots of a face's 3x3 block (wedges w, row-major): looked up in the
 * rows (every face's wedges are in each other's) rather than stored, 36
 * bytes a face less. */
void erdp_wedge_graph_face_slots(const erdp_wedge_graph *g, const uint32_t w[3],
                                 uint32_t slot[9]);
void erdp_wedge_graph_free(erdp_wedge_graph *g, const erd_allocator *a);

/* y = A x for the values val (pattern g). */
void erdp_csr_mul(const erdp_wedge_graph *g, const double *val, const double *x, double *y);

/* Solve A x = b over the unknowns with free_mask[k] != 0 (the others keep
 * their value in x; b must already include their coupling, or the caller
 * accepts A x = b only on free rows). x holds the start on entry. Stops at
 * ||r|| <= tol*||b_free|| or max_iter. Returns the iteration count, or -1 on
 * allocation failure. */
int erdp_cg_solve(const erdp_wedge_graph *g, const double *val, const double *b,
                  const uint8_t *free_mask, double tol, uint32_t max_iter, double *x,
                  const erd_allocator *a);

#endif
