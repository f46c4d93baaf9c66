/* Shared helpers for the command-line tools: uniform error messages and
 * small argument parsing. Tools use only the public API. */
#ifndef ERD_TOOLS_CLI_H
#define ERD_TOOLS_CLI_H

#include <stdio.h>

#include "erd.h"

/* Set once by main() so that every message starts with the tool's name. */
extern const char *cli_tool_name;

/* Print "tool: what: reason" to stderr. `what` may be NULL. */
void cli_error(const char *what, const char *reason);
/* Print "tool: what: <status string>[: detail]"; returns 1 (an exit code). */
int cli_status_error(const char *what, erd_status st, const erd_error *err);
/* Print the version line "tool (liberd X.Y.Z)". */
void cli_print_version(void);
/* Parse a non-negative decimal or fractional number; 0 on success. */
int cli_parse_double(const char *s, double *out);
/* Parse an unsigned integer in [min, max]; 0 on success. */
int cli_parse_uint(const char *s, unsigned long min, unsigned long max, unsigned long *out);
/* NAME=VALUE (--set): set the generator's tuning option NAME
 * (erd_generate_options_set); 0 on success, -1 after printing why not (an
 * unknown name, a malformed or out-of-range value: a usage error). */
int cli_set_generate_option(erd_generate_options *o, const char *arg);
/* The tuning options, their defaults per preset, ranges and meanings
 * (--list-options). */
void cli_list_generate_options(FILE *f);

#endif
