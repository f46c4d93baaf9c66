/* The golden vectors of formats/vectors/ (formats/erd.md 9): how each is
 * made, and for the ones added to cover a decoding path, a check that the
 * vector still takes that path. Test code only (test_codec.c). */
#ifndef ERD_TEST_VECTORS_H
#define ERD_TEST_VECTORS_H

#include <stddef.h>

#include "erd.h"

size_t tu_vector_count(void);

/* File name of vector i (0-based: vector i + 1), e.g. "v1-1x1-8bit.erd". */
void tu_vector_name(size_t i, char *buf, size_t cap);

/* The file of vector i, made as its recipe says (erd_encode of a random or a
 * hand-built mesh, or for v9 a payload written by hand), into a fresh
 * buffer. */
void tu_vector_make(size_t i, erd_buffer *file);

/* Fails the current test unless vector i, whose decoded mesh is `decoded`,
 * takes the decoding path it was added for (formats/erd.md 9). Nothing to
 * check for v1 .. v8. */
void tu_vector_check_path(size_t i, const erd_mesh *decoded);

#endif
