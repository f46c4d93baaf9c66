/* libpng glue shared by the PNG reader and writer (include only when
 * ERD_HAVE_PNG): libpng allocates through the caller's allocator and
 * reports errors into a message buffer instead of printing. */
#ifndef ERDP_PNG_COMMON_H
#define ERDP_PNG_COMMON_H

#include <png.h>

#include "image/image_io.h"

/* First member of the reader and writer state: libpng's error and memory
 * pointers point at it. */
typedef struct erdp_png_base {
    const erd_allocator *alloc;
    int nomem;     /* an allocation failed: report ERD_E_NOMEM */
    char msg[160]; /* libpng's error message, when it raised one */
} erdp_png_base;

/* The largest block libpng may allocate. Nothing it needs for a valid image
 * comes near: its row buffers hold at most 65535 pixels of 8 bytes, and its
 * chunk buffers are capped at 8 MiB (png_set_chunk_malloc_max). Yet libpng
 * 1.6.39 sizes the buffer of an ancillary chunk such as sPLT from the
 * length the chunk declares, before that cap applies: fuzz_image found a
 * 41-byte file that made it ask for 1.9 GB. Refused, an ancillary chunk is
 * skipped; any other refusal makes libpng fail the read, a format error. */
#define ERDP_PNG_MAX_ALLOC ((png_alloc_size_t)16 << 20)

/* libpng's error callback must not return; it unwinds to the setjmp in the
 * guarded function of the reader or writer. */
static inline void erdp_png_error_cb(png_structp png, png_const_charp msg)
{
    erdp_png_base *b = png_get_error_ptr(png);
    erdp_format(b->msg, sizeof b->msg, "%s", msg ? msg : "libpng error");
    png_longjmp(png, 1);
}

static inline void erdp_png_warning_cb(png_structp png, png_const_charp msg)
{
    (void)png; /* warnings (e.g. a bad ancillary CRC) never fail a read */
    (void)msg;
}

static inline png_voidp erdp_png_alloc_cb(png_structp png, png_alloc_size_t n)
{
    erdp_png_base *b = png_get_mem_ptr(png);
    void *p;
    if (n > ERDP_PNG_MAX_ALLOC)
        return NULL;
    p = erdp_malloc(b->alloc, n);
    if (p == NULL)
        b->nomem = 1;
    return p;
}

static inline void erdp_png_free_cb(png_structp png, png_voidp p)
{
    erdp_png_base *b = png_get_mem_ptr(png);
    erdp_free(b->alloc, p);
}

/* Status after libpng gave up: memory failures are not format errors. */
static inline erd_status erdp_png_status(const erdp_png_base *b, erd_status fallback)
{
    return b->nomem ? ERD_E_NOMEM : fallback;
}

#endif
