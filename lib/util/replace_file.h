/*
 * Replacing a file without ever leaving a partial one: the data goes to a
 * new temporary file in the target's directory, which is renamed over the
 * target only once it is complete (POSIX rename is atomic), and removed on
 * every error. A target that is not a regular file (a device such as
 * /dev/null, a FIFO, a socket) cannot be replaced that way and is written in
 * place. A symbolic link is followed: its target file is replaced and the
 * link kept.
 *
 * Plain C and POSIX, no liberd types and no allocation: the library
 * (erd_image_write_file, erd_encode_file) and the command-line tools compile
 * this one file, the tools so that their signal handler can remove the
 * temporary file (see `armed`). Two phases, so that a tool writing several
 * outputs renames them only once all of them are written.
 */
#ifndef ERDP_REPLACE_FILE_H
#define ERDP_REPLACE_FILE_H

#include <signal.h>
#include <stddef.h>

/* Longest target path (after following a symbolic link) handled. */
#define ERDP_REPLACE_PATH_CAP 4096

typedef struct erdp_replace {
    char target[ERDP_REPLACE_PATH_CAP];      /* the file replaced */
    char tmp[ERDP_REPLACE_PATH_CAP + 64];    /* the temporary file */
    /* Nonzero while tmp may exist: set before it is created, cleared once
     * it is renamed or removed. tmp is complete whenever armed is set, so a
     * signal handler may call unlink(tmp) when armed is nonzero (both are
     * async-signal-safe). */
    volatile sig_atomic_t armed;
    int direct;                              /* written in place: nothing to rename */
} erdp_replace;

/* Phase one: write size bytes to a new temporary file next to `path` (or
 * in place, for a target that is not a regular file). The temporary file
 * gets the mode of the file it will replace, or 0666 less the umask for a
 * new one. Returns 0, or an errno value with *step naming what failed
 * ("cannot create", "write error", ...); on error nothing is left behind.
 * Path "-" is not special. */
int erdp_replace_write(erdp_replace *r, const char *path, const void *data, size_t size,
                       const char **step);

/* Phase two: rename the temporary file over the target (nothing to do for
 * a target written in place). 0, or an errno value (*step set) after the
 * temporary file was removed. */
int erdp_replace_commit(erdp_replace *r, const char **step);

/* Instead of phase two: remove the temporary file. Safe to call twice. */
void erdp_replace_abort(erdp_replace *r);

#endif
