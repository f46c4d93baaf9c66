/*
 * liberd — common definitions: version, status codes, allocator, errors.
 *
 * Part of the public API; include <erd.h> rather than this file directly.
 * Everything here is plain C99 with fixed-width types so that the ABI is the
 * same for every compiler and every FFI.
 */
#ifndef ERD_COMMON_H
#define ERD_COMMON_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ERD_API marks exported functions; it appears in the headers only. The
 * library is compiled with hidden visibility and a version script (ELF), or
 * exports through __declspec (Windows DLLs: define ERD_STATIC when linking
 * the static library instead); consumers elsewhere see a plain declaration.
 * The Windows branch is not tested by this project's CI. */
#if defined(_WIN32) || defined(__CYGWIN__)
#if defined(ERD_BUILDING_LIBRARY)
#define ERD_API __declspec(dllexport)
#elif defined(ERD_STATIC)
#define ERD_API
#else
#define ERD_API __declspec(dllimport)
#endif
#elif defined(ERD_BUILDING_LIBRARY) && defined(__GNUC__)
#define ERD_API __attribute__((visibility("default")))
#else
#define ERD_API
#endif

/* ---------------------------------------------------------------- version */

#define ERD_VERSION_MAJOR 0
#define ERD_VERSION_MINOR 1
#define ERD_VERSION_PATCH 0
/** MAJOR*10000 + MINOR*100 + PATCH, as in zstd. */
#define ERD_VERSION_NUMBER \
    (ERD_VERSION_MAJOR * 10000 + ERD_VERSION_MINOR * 100 + ERD_VERSION_PATCH)
#define ERD_VERSION_STRING "0.1.0"

/** Run-time version number of the linked library; compare with
 *  ERD_VERSION_NUMBER to detect a header/library mismatch. */
ERD_API uint32_t erd_version_number(void);

/** Run-time version string of the linked library, e.g. "0.1.0". Static. */
ERD_API const char *erd_version_string(void);

/* ----------------------------------------------------------------- status */

/**
 * Result of every fallible call. Values are pinned forever; new codes may be
 * added. Zero is success, positive values are informational successes, and
 * negative values are errors. A call that returns an error leaves its handle
 * and outputs as they were (validate first, then mutate).
 */
typedef enum erd_status {
    ERD_OK = 0,
    ERD_DUPLICATE = 1,          /**< point already present: its id is returned */
    ERD_E_NOMEM = -1,           /**< an allocation failed */
    ERD_E_INVALID_ARG = -2,     /**< NULL, out-of-range or inconsistent argument */
    ERD_E_IO = -3,              /**< the operating system failed to read or write */
    ERD_E_FORMAT = -4,          /**< malformed or truncated input data */
    ERD_E_UNSUPPORTED = -5,     /**< well-formed input that liberd does not handle */
    ERD_E_LIMIT = -6,           /**< input exceeds a size or resource limit */
    ERD_E_OUT_OF_DOMAIN = -7,   /**< coordinate outside the triangulation domain */
    ERD_E_CROSSING = -8,        /**< constraint would properly cross another one */
    ERD_E_CHECKSUM = -9,        /**< stored checksum does not match the data */
    ERD_E_INTERNAL = -10,       /**< invariant violated: a bug in liberd */
    ERD_E_BUFFER_TOO_SMALL = -11 /**< caller buffer too small; required size reported */
} erd_status;

/** Short static English description of a status, never NULL. Unknown codes
 *  give "unknown status". */
ERD_API const char *erd_status_string(erd_status status);

/** Stable identifier of a status, e.g. "ERD_E_FORMAT". Static, never NULL. */
ERD_API const char *erd_status_name(erd_status status);

/**
 * Optional detailed error report for calls that have no handle to keep a
 * message in (readers, decoders, creators). Pass NULL to ignore. On error the
 * library fills `status` and a NUL-terminated English `message` that names
 * the reason (never a file name: the caller knows it). Untouched on success.
 *
 * Frozen: this layout never changes (no `size` field), because callers
 * declare it on the stack by the million and a status and a message are all
 * a failure report needs; anything richer would be a new type.
 */
typedef struct erd_error {
    erd_status status;
    char message[200];
} erd_error;

/* -------------------------------------------------------------- allocator */

/**
 * Custom memory functions, passed at creation time (NULL means the C
 * library's malloc/realloc/free). Either set all three functions or leave
 * `alloc` NULL. The library copies the struct, so it may live on the stack.
 * Functions must behave as their C counterparts; `ud` is passed through.
 *
 * Frozen: the three C allocation functions and a user pointer are the whole
 * interface of an allocator (as in zstd's and libdeflate's), so the layout
 * never changes; an aligned or sized variant would be a new type.
 */
typedef struct erd_allocator {
    void *(*alloc)(void *ud, size_t size);
    void *(*realloc)(void *ud, void *ptr, size_t size);
    void (*free)(void *ud, void *ptr);
    void *ud;
} erd_allocator;

/* ---------------------------------------------------------------- buffers */

/**
 * A byte buffer that the library fills (encoders, image writers). Initialise
 * with erd_buffer_init(); read `data[0..size)`; release with
 * erd_buffer_free(). `capacity` and `alloc` are the library's bookkeeping.
 *
 * Frozen: data, size, capacity and the allocator that owns them describe a
 * growable byte array completely, so the layout never changes.
 */
typedef struct erd_buffer {
    uint8_t *data;
    size_t size;
    size_t capacity;
    erd_allocator alloc;
} erd_buffer;

/** Make `buffer` empty, using `alloc` (NULL: malloc) for its storage.
 *  ERD_OK or ERD_E_INVALID_ARG. */
ERD_API erd_status erd_buffer_init(erd_buffer *buffer, const erd_allocator *alloc);

/** Release the storage and make the buffer empty. NULL is a no-op. */
ERD_API void erd_buffer_free(erd_buffer *buffer);

#ifdef __cplusplus
}
#endif

#endif /* ERD_COMMON_H */
