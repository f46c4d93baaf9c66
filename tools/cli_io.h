/* Whole-file input and output for the tools, with "-" meaning stdin or
 * stdout. Errors are printed as "tool: path: reason".
 *
 * Outputs never leave a partial file: each is written to a temporary file
 * in its directory and renamed over the target only when every output of
 * the run is complete (lib/util/replace_file.c, the library's own writer);
 * an error removes them, and so does SIGINT, SIGTERM or SIGHUP (the
 * handler cli_io_init installs). Devices and FIFOs such as /dev/null are
 * written in place. */
#ifndef ERD_TOOLS_CLI_IO_H
#define ERD_TOOLS_CLI_IO_H

#include <stddef.h>
#include <stdint.h>

/* Most outputs one cli_write_outputs call writes. */
#define CLI_MAX_OUTPUTS 4

/* Install the signal handlers that remove temporary files, and ignore
 * SIGXFSZ so that a file size limit is a write error. Once, from main(). */
void cli_io_init(void);

/* Read all of `path` ("-": stdin) into a malloc'ed buffer, at most `limit`
 * bytes. 0 on success, else 1 after printing the error (a directory, a
 * missing file and a read error are reported alike, with the system's
 * reason). */
int cli_read_all(const char *path, uint64_t limit, uint8_t **data, size_t *size);

/* One output: bytes for a path ("-": stdout). */
typedef struct cli_output {
    const char *path;
    const void *data;
    size_t size;
} cli_output;

/* Write every output, all or none: each goes to its temporary file; only
 * when all are written are they renamed over their targets. 0, or 1 after
 * printing the first error (every temporary file removed). n <=
 * CLI_MAX_OUTPUTS. */
int cli_write_outputs(const cli_output *outputs, int n);

/* cli_write_outputs() of one output. */
int cli_write_all(const char *path, const void *data, size_t size);

/* 1 when `output` names the same existing regular file as `input` (same
 * device and inode; "-" is stdin for the input, stdout for the output), so
 * writing it would destroy the input; 0 otherwise. */
int cli_same_file(const char *input, const char *output);

/* 0 when `dir` is an existing directory, else 1 after printing why not
 * (checked before any input of -O DIR is read). */
int cli_check_dir(const char *dir);

/* 1 when `path` is "-" or an existing file that is not a regular file (a
 * device such as /dev/null, a FIFO): written in place, with no name to
 * choose a format from. */
int cli_is_stream(const char *path);

/* A growable byte buffer for outputs built in memory (SVG). */
typedef struct cli_buf {
    char *data;
    size_t size, cap;
    int failed; /* an allocation failed: the contents are incomplete */
} cli_buf;

/* printf into the buffer (appends). */
void cli_buf_printf(cli_buf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
void cli_buf_append(cli_buf *b, const void *data, size_t n);
void cli_buf_free(cli_buf *b);

#endif
