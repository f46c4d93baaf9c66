/*
 * Private helpers shared by every module: allocation through the caller's
 * allocator, checked size arithmetic, detail messages, growable arrays.
 * Internal names use the erdp_ prefix, which the version script never exports.
 */
#ifndef ERDP_UTIL_H
#define ERDP_UTIL_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include "erd.h"

/* Resolve an optional user allocator into a complete one (the C library's
 * functions where the user gave none). Returns ERD_E_INVALID_ARG when the
 * user set `alloc` but not `realloc` and `free`. */
erd_status erdp_allocator_resolve(const erd_allocator *user, erd_allocator *out);

void *erdp_malloc(const erd_allocator *a, size_t size);
void *erdp_calloc(const erd_allocator *a, size_t count, size_t size); /* zeroed, checked */
void *erdp_realloc(const erd_allocator *a, void *ptr, size_t size);
void erdp_free(const erd_allocator *a, void *ptr);
/* count*size bytes, NULL on overflow or failure. */
void *erdp_malloc_array(const erd_allocator *a, size_t count, size_t size);
void *erdp_realloc_array(const erd_allocator *a, void *ptr, size_t count, size_t size);

/* Checked arithmetic: return 1 on overflow (and leave *out unspecified). */
int erdp_mul_overflow(size_t a, size_t b, size_t *out);
int erdp_add_overflow(size_t a, size_t b, size_t *out);

/* Fill a detail-message buffer (printf-style; truncates safely). */
void erdp_format(char *buf, size_t cap, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
void erdp_vformat(char *buf, size_t cap, const char *fmt, va_list ap);

/* Report an error through an optional erd_error; returns `status`. */
erd_status erdp_fail(erd_error *err, erd_status status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Growable array of fixed-size elements. Zero-initialise before use. */
typedef struct erdp_vec {
    void *data;
    size_t len;  /* elements in use */
    size_t cap;  /* elements allocated */
    size_t elem; /* bytes per element */
} erdp_vec;

void erdp_vec_init(erdp_vec *v, size_t elem);
erd_status erdp_vec_reserve(erdp_vec *v, const erd_allocator *a, size_t count);
erd_status erdp_vec_push(erdp_vec *v, const erd_allocator *a, const void *elem);
void erdp_vec_free(erdp_vec *v, const erd_allocator *a);

/* Versioned structs (their first field is `size_t size`).
 *
 * erdp_options_read: `dst` holds the library's defaults (dst_size bytes);
 * overlay the caller's struct `src`, whose own size field tells how much of it
 * exists. A struct shorter than `min_size` (the first released layout) is
 * refused; one longer than the library's (from a newer header) is accepted
 * only if the extra bytes are zero, so no unknown feature is silently
 * ignored. On success dst->size is dst_size. ERD_OK or ERD_E_INVALID_ARG.
 *
 * erdp_output_write: copy a result the library filled completely (`src`,
 * src_size bytes) into the caller's `dst`, writing no more than dst->size
 * bytes and keeping dst->size. ERD_OK, or ERD_E_INVALID_ARG if dst->size is
 * smaller than min_size. */
erd_status erdp_options_read(void *dst, size_t dst_size, const void *src, size_t min_size);
erd_status erdp_output_write(void *dst, const void *src, size_t src_size, size_t min_size);

/* erd_buffer growth: make room for `extra` more bytes / append bytes. */
erd_status erdp_buffer_reserve(erd_buffer *b, size_t extra);
erd_status erdp_buffer_append(erd_buffer *b, const void *data, size_t n);

/* Write `size` bytes to `path`, replacing the file only once they are all
 * written (util/replace_file.h: a temporary file in the same directory,
 * renamed; removed on any error; devices and FIFOs written in place).
 * ERD_OK or ERD_E_IO with the failed step and the system's reason. */
erd_status erdp_write_file(const char *path, const void *data, size_t size, erd_error *err);

#endif /* ERDP_UTIL_H */
