/* Shared helpers for the command-line tools: uniform error messages, one
 * option parser (getopt_long's syntax) whose table also writes --help and
 * the man page, and small value parsers. Tools use only the public API. */
#ifndef ERD_TOOLS_CLI_H
#define ERD_TOOLS_CLI_H

#include <stdio.h>

#include "erd.h"

/* Set once by main() so that every message starts with the tool's name. */
extern const char *cli_tool_name;

/* Print "tool: what: reason" to stderr. `what` may be NULL. */
void cli_error(const char *what, const char *reason);
/* cli_error with a printf-style reason. */
void cli_errorf(const char *what, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* A usage error about an option's value: "tool: OPT VAL: reason"; returns 2
 * (the exit code). */
int cli_usage_error(const char *opt, const char *val, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* Print "tool: what: <status string>[: detail]"; returns 1 (an exit code). */
int cli_status_error(const char *what, erd_status st, const erd_error *err);
/* Print the version line "tool (liberd X.Y.Z)". */
void cli_print_version(void);

/* ------------------------------------------------------------- options */

/* One option of a tool. The table ends with an entry whose name is NULL. */
typedef struct cli_opt {
    const char *name;    /* long name without "--", e.g. "output" */
    char short_name;     /* 'o', or 0 */
    const char *metavar; /* NULL: a flag; "FILE": one value; "ORIG F": two values */
    int id;              /* passed to the handler (>= 0) */
    const char *help;    /* what it does; '\n' separates lines */
} cli_opt;

/* A tool's interface: what --help and --man print and what cli_parse reads. */
typedef struct cli_spec {
    const char *summary;     /* one line: what the tool is (man page NAME) */
    const char *usage;       /* synopsis lines without "usage: ", '\n'-separated */
    const char *description; /* paragraphs, '\n'-separated lines, "\n\n" between */
    const cli_opt *options;
    const char *notes;       /* text after the options (may be NULL) */
} cli_spec;

/* The id cli_parse gives a positional argument (an operand). */
#define CLI_OPERAND (-1)

/* Called for each option and operand in order: `opt` is the option as the
 * user wrote it ("-n", "--size"; the operand itself for CLI_OPERAND),
 * `val` and `val2` its values (NULL when it has none). Returns 0, or 2
 * after printing a usage error. */
typedef int (*cli_handler)(void *ud, int id, const char *opt, const char *val,
                           const char *val2);

/* Parse argv the way getopt_long does: "--name VALUE", "--name=VALUE", a
 * unique prefix of a long name, "-x VALUE", "-xVALUE", flags bundled
 * ("-vq"), "--" ending the options, "-" an operand. --help, --version and
 * --man (the man page, roff) are built in. Returns -1 when the tool should
 * go on, else the exit status to return (0 after --help, 2 after a usage
 * error, printed as "tool: OPTION: reason"). */
int cli_parse(const cli_spec *spec, int argc, char **argv, cli_handler handle, void *ud);

/* Print --help of `spec` to f (the usage line alone when brief). */
void cli_print_help(const cli_spec *spec, FILE *f);

/* ------------------------------------------------------- value parsers */

/* Parse a non-negative decimal or fractional number; 0 on success. */
int cli_parse_double(const char *s, double *out);
/* Parse an unsigned integer in [min, max]; 0 on success. */
int cli_parse_uint(const char *s, unsigned long min, unsigned long max, unsigned long *out);
/* Parse a byte count: digits with an optional suffix k (1000), M (10^6),
 * G (10^9), Ki (1024), Mi, Gi, each optionally followed by B ("16kB",
 * "2KiB", "1500"). 0 on success, value >= 1. */
int cli_parse_bytes(const char *s, uint64_t *out);

/* NAME=VALUE (--set): set the generator's tuning option NAME
 * (erd_generate_options_set); 0 on success, 2 after printing why not (an
 * unknown name, a malformed or out-of-range value: a usage error). */
int cli_set_generate_option(erd_generate_options *o, const char *arg);
/* The tuning options, their defaults per preset, ranges and meanings
 * (--list-options). */
void cli_list_generate_options(FILE *f);

/* --max-pixels N and --max-bytes N, shared by every tool that reads
 * images or .erd files: the readers' and the decoder's limits. */
typedef struct cli_limits {
    uint64_t max_pixels; /* 0: the library's default */
    uint64_t max_bytes;  /* 0: the library's default */
} cli_limits;
/* Parse the value of --max-pixels (bytes = 0) or --max-bytes (bytes = 1)
 * into l; 0 or 2 after printing a usage error. */
int cli_parse_limit(cli_limits *l, int bytes, const char *opt, const char *val);
/* Reader options with the limits applied (flags as given). */
void cli_read_options(const cli_limits *l, uint32_t flags, erd_read_options *o);
/* Decoder limits with the limits applied: max_pixels, and max_bytes as
 * max_memory. */
void cli_decode_limits(const cli_limits *l, erd_decode_limits *d);

/* The option table rows of the two limits (ids given), for a tool's table. */
#define CLI_LIMIT_OPTIONS(id_pixels, id_bytes)                                                \
    {"max-pixels", 0, "N", (id_pixels),                                                      \
     "refuse inputs of more than N pixels (default 2^28 for images,\n"                       \
     "2^26 for .erd files); raise it for larger inputs"},                                    \
    {                                                                                         \
        "max-bytes", 0, "BYTES", (id_bytes),                                                  \
            "refuse inputs that need more than BYTES of memory to read (default\n"           \
            "1 GiB; suffixes k, M, G, Ki, Mi, Gi)"                                            \
    }

/* --------------------------------------------------- file name helpers */

/* DIR/BASE.EXT from an input path: BASE is the input's file name without
 * its directory and its last extension. 0, or 1 after printing the error
 * (no room, or an input without a name such as "-"). */
int cli_output_name(const char *dir, const char *input, const char *ext, char *out,
                    size_t cap);

#endif
