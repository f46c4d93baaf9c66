/*
 * Vertex removal from the canonical CDT (private to liberd): what thinning
 * and exchange passes of the generator need.
 */
#ifndef ERDP_GEOMETRY_CDT_REMOVE_H
#define ERDP_GEOMETRY_CDT_REMOVE_H

#include "erd.h"

/*
 * Remove vertex v, which must not be a corner (ids 0..3) and must have no
 * constrained edge, and restore the triangulation to the canonical CDT of
 * the vertices and constraints left (formats/cdt.md: the same as building
 * it anew, but for the numbering). Its star is retriangulated by ear
 * clipping and Lawson flips with the perturbed incircle.
 *
 * Ids stay dense: the vertex with the largest id takes id v (*moved receives
 * its old id, or ERD_NONE when v was the last), and the triangles in the
 * last slots fill the slots freed: *ntmoves (0..2) pairs (old id, new id)
 * in tmoves, in the order they were made (a later move may take a triangle
 * an earlier one wrote). The triangulation changes only in the star of v
 * and, for the moved vertex and triangles, in their numbering.
 * *touched (if not NULL) receives the ids, after the moves, of the
 * triangles the retriangulation wrote, each once (*ntouched of them; valid
 * until the next call on the handle): with the moved ones, every triangle
 * whose corners or flags may differ from before (the moved vertex's star
 * aside, where only its id changed).
 *
 * ERD_OK; ERD_E_INVALID_ARG (NULL, bad id, a corner, a constrained edge at
 * v); ERD_E_UNSUPPORTED (1-D domain); ERD_E_NOMEM (nothing changed);
 * ERD_E_INTERNAL (corrupt triangulation).
 */
erd_status erdp_cdt_remove_vertex(erd_cdt *cdt, uint32_t v, uint32_t *moved, uint32_t tmoves[4],
                                  uint32_t *ntmoves, const uint32_t **touched,
                                  uint32_t *ntouched);

#endif
