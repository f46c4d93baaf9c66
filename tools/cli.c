#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

const char *cli_tool_name = "erd";

void cli_error(const char *what, const char *reason)
{
    if (what != NULL)
        fprintf(stderr, "%s: %s: %s\n", cli_tool_name, what, reason);
    else
        fprintf(stderr, "%s: %s\n", cli_tool_name, reason);
}

int cli_status_error(const char *what, erd_status st, const erd_error *err)
{
    const char *reason = erd_status_string(st);
    if (err != NULL && err->status == st && err->message[0] != '\0') {
        if (what != NULL)
            fprintf(stderr, "%s: %s: %s: %s\n", cli_tool_name, what, reason, err->message);
        else
            fprintf(stderr, "%s: %s: %s\n", cli_tool_name, reason, err->message);
    } else {
        cli_error(what, reason);
    }
    return 1;
}

void cli_print_version(void)
{
    printf("%s (liberd %s)\n", cli_tool_name, erd_version_string());
}

int cli_parse_double(const char *s, double *out)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (errno != 0 || end == s || *end != '\0' || !(v >= 0.0))
        return -1;
    *out = v;
    return 0;
}

int cli_parse_uint(const char *s, unsigned long min, unsigned long max, unsigned long *out)
{
    char *end;
    unsigned long v;
    if (*s < '0' || *s > '9')
        return -1;
    errno = 0;
    v = strtoul(s, &end, 10);
    if (errno != 0 || *end != '\0' || v < min || v > max)
        return -1;
    *out = v;
    return 0;
}

int cli_set_generate_option(erd_generate_options *o, const char *arg)
{
    const char *eq = strchr(arg, '=');
    char name[64];
    erd_error err;
    size_t n;
    if (eq == NULL || (n = (size_t)(eq - arg)) == 0 || n >= sizeof name) {
        cli_error(arg, "--set needs NAME=VALUE (see --list-options)");
        return -1;
    }
    memcpy(name, arg, n);
    name[n] = '\0';
    err.message[0] = '\0';
    if (erd_generate_options_set(o, name, eq + 1, &err) != ERD_OK) {
        cli_error(arg, err.message);
        return -1;
    }
    return 0;
}

void cli_list_generate_options(FILE *f)
{
    uint32_t i, n = erd_generate_option_count();
    fprintf(f, "%-22s %-8s %-10s %-10s %s\n", "name", "kind", "mesh", "codec",
            "range: meaning");
    for (i = 0; i < n; i++) {
        erd_option_info info;
        char range[80];
        info.size = sizeof info;
        if (erd_generate_option_info(i, &info) != ERD_OK)
            continue;
        if (info.kind == ERD_OPTION_BOOLEAN)
            snprintf(range, sizeof range, "0 or 1");
        else if (info.constraint[0] != '\0' && info.kind == ERD_OPTION_INTEGER &&
                 strcmp(info.constraint, "odd") != 0)
            snprintf(range, sizeof range, "%s", info.constraint);
        else
            snprintf(range, sizeof range, "%s%c%.10g, %.10g%c", info.constraint[0] ? "odd " : "",
                     info.flags & ERD_OPTION_MIN_EXCLUSIVE ? '(' : '[', info.min, info.max,
                     info.flags & ERD_OPTION_MAX_EXCLUSIVE ? ')' : ']');
        fprintf(f, "%-22s %-8s %-10.10g %-10.10g %s: %s\n", info.name,
                info.kind == ERD_OPTION_REAL      ? "real"
                : info.kind == ERD_OPTION_INTEGER ? "integer"
                                                  : "boolean",
                info.default_mesh, info.default_codec, range, info.description);
    }
}
