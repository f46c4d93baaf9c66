#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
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

void cli_errorf(const char *what, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    cli_error(what, msg);
}

int cli_usage_error(const char *opt, const char *val, const char *fmt, ...)
{
    char msg[512], what[160];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    snprintf(what, sizeof what, "%s %s", opt, val);
    cli_error(what, msg);
    return 2;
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
    char name[64], what[128];
    erd_error err;
    size_t n;
    snprintf(what, sizeof what, "--set %s", arg);
    if (eq == NULL || (n = (size_t)(eq - arg)) == 0 || n >= sizeof name) {
        cli_error(what, "needs NAME=VALUE (see --list-options)");
        return 2;
    }
    memcpy(name, arg, n);
    name[n] = '\0';
    err.message[0] = '\0';
    if (erd_generate_options_set(o, name, eq + 1, &err) != ERD_OK) {
        cli_error(what, err.message);
        return 2;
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

/* ---------------------------------------------------------------- parser */

enum { ID_HELP = -100, ID_VERSION = -101, ID_MAN = -102 };

static const cli_opt builtins[] = {
    {"help", 'h', NULL, ID_HELP, "print this help and exit"},
    {"version", 0, NULL, ID_VERSION, "print the version and exit"},
    {"man", 0, NULL, ID_MAN, "print this help as a man page (roff) and exit"},
    {NULL, 0, NULL, 0, NULL},
};

static int two_values(const cli_opt *o)
{
    return o->metavar != NULL && strchr(o->metavar, ' ') != NULL;
}

/* The option of long name `name` (n characters): exact, else the unique
 * option it is a prefix of. NULL after printing why not. */
static const cli_opt *find_long(const cli_spec *spec, const char *name, size_t n,
                                const char *written)
{
    const cli_opt *tables[2], *found = NULL, *o;
    int t, matches = 0;
    tables[0] = spec->options;
    tables[1] = builtins;
    for (t = 0; t < 2; t++)
        for (o = tables[t]; o->name != NULL; o++)
            if (strlen(o->name) == n && strncmp(o->name, name, n) == 0)
                return o;
    for (t = 0; t < 2; t++)
        for (o = tables[t]; o->name != NULL; o++)
            if (strncmp(o->name, name, n) == 0) {
                if (matches++ == 0)
                    found = o;
            }
    if (matches == 1)
        return found;
    if (matches == 0)
        cli_error(written, "unknown option (see --help)");
    else
        cli_errorf(written, "ambiguous option (--%s or another; see --help)", found->name);
    return NULL;
}

static const cli_opt *find_short(const cli_spec *spec, char c)
{
    const cli_opt *tables[2], *o;
    int t;
    tables[0] = spec->options;
    tables[1] = builtins;
    for (t = 0; t < 2; t++)
        for (o = tables[t]; o->name != NULL; o++)
            if (o->short_name == c)
                return o;
    return NULL;
}

static void print_man(const cli_spec *spec);

static int dispatch(const cli_spec *spec, const cli_opt *o, const char *opt, const char *val,
                    const char *val2, cli_handler handle, void *ud)
{
    switch (o->id) {
    case ID_HELP:
        cli_print_help(spec, stdout);
        return 0;
    case ID_VERSION:
        cli_print_version();
        return 0;
    case ID_MAN:
        print_man(spec);
        return 0;
    default:
        break;
    }
    return handle(ud, o->id, opt, val, val2) ? 2 : -1;
}

int cli_parse(const cli_spec *spec, int argc, char **argv, cli_handler handle, void *ud)
{
    int i, operands_only = 0, rc;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (operands_only || a[0] != '-' || a[1] == '\0') {
            if (handle(ud, CLI_OPERAND, a, a, NULL) != 0)
                return 2;
            continue;
        }
        if (strcmp(a, "--") == 0) {
            operands_only = 1;
            continue;
        }
        if (a[1] == '-') {
            const char *name = a + 2, *eq = strchr(name, '='), *val = NULL, *val2 = NULL;
            size_t n = eq != NULL ? (size_t)(eq - name) : strlen(name);
            char written[80];
            const cli_opt *o;
            snprintf(written, sizeof written, "%.*s", (int)(n + 2 < 70 ? n + 2 : 70), a);
            if ((o = find_long(spec, name, n, written)) == NULL)
                return 2;
            snprintf(written, sizeof written, "--%s", o->name);
            if (o->metavar == NULL && eq != NULL) {
                cli_error(written, "takes no value");
                return 2;
            }
            if (o->metavar != NULL) {
                val = eq != NULL ? eq + 1 : i + 1 < argc ? argv[++i] : NULL;
                if (val != NULL && two_values(o))
                    val2 = i + 1 < argc ? argv[++i] : NULL;
                if (val == NULL || (two_values(o) && val2 == NULL)) {
                    cli_errorf(written, "needs %s (see --help)", o->metavar);
                    return 2;
                }
            }
            if ((rc = dispatch(spec, o, written, val, val2, handle, ud)) >= 0)
                return rc;
            continue;
        }
        {
            size_t k;
            for (k = 1; a[k] != '\0'; k++) {
                const cli_opt *o = find_short(spec, a[k]);
                const char *val = NULL, *val2 = NULL;
                char written[3] = {'-', a[k], '\0'};
                if (o == NULL) {
                    cli_error(written, "unknown option (see --help)");
                    return 2;
                }
                if (o->metavar != NULL) {
                    val = a[k + 1] != '\0' ? a + k + 1 : i + 1 < argc ? argv[++i] : NULL;
                    if (val != NULL && two_values(o))
                        val2 = i + 1 < argc ? argv[++i] : NULL;
                    if (val == NULL || (two_values(o) && val2 == NULL)) {
                        cli_errorf(written, "needs %s (see --help)", o->metavar);
                        return 2;
                    }
                }
                if ((rc = dispatch(spec, o, written, val, val2, handle, ud)) >= 0)
                    return rc;
                if (o->metavar != NULL)
                    break; /* the rest of the word was its value */
            }
        }
    }
    return -1;
}

/* ------------------------------------------------------- help and man */

#define HELP_COLUMN 28
#define HELP_WIDTH 79

static const char exit_status_text[] =
    "0 on success, 1 on an error, 2 on a usage error. Every error is one\n"
    "line on stderr, \"TOOL: FILE: reason\" (for a usage error FILE is the\n"
    "option and its value).";

/* Print each line of text after `indent` spaces. */
static void put_lines(FILE *f, const char *text, int indent)
{
    const char *p = text;
    while (*p != '\0') {
        const char *e = strchr(p, '\n');
        size_t n = e != NULL ? (size_t)(e - p) : strlen(p);
        if (n > 0)
            fprintf(f, "%*s%.*s\n", indent, "", (int)n, p);
        else
            fputc('\n', f);
        p += n + (e != NULL);
    }
}

static void option_left(const cli_opt *o, char *buf, size_t cap)
{
    if (o->short_name != 0)
        snprintf(buf, cap, "  -%c, --%s%s%s", o->short_name, o->name, o->metavar ? " " : "",
                 o->metavar ? o->metavar : "");
    else
        snprintf(buf, cap, "      --%s%s%s", o->name, o->metavar ? " " : "",
                 o->metavar ? o->metavar : "");
}

/* Print `text` (newlines count as spaces) word-wrapped into the columns
 * [col, HELP_WIDTH), the first line starting at column `at` <= col. */
static void put_wrapped(FILE *f, const char *text, int at, int col)
{
    const char *p = text;
    int x = at, first = 1;
    if (at < col)
        x += fprintf(f, "%*s", col - at, "");
    while (*p != '\0') {
        size_t n;
        while (*p == ' ' || *p == '\n')
            p++;
        n = strcspn(p, " \n");
        if (n == 0)
            break;
        if (!first && x + 1 + (int)n > HELP_WIDTH) {
            fprintf(f, "\n%*s", col, "");
            x = col;
            first = 1;
        }
        x += fprintf(f, "%s%.*s", first ? "" : " ", (int)n, p);
        first = 0;
        p += n;
    }
    fputc('\n', f);
}

static void help_options(FILE *f, const cli_opt *o)
{
    for (; o->name != NULL; o++) {
        char left[96];
        int n;
        option_left(o, left, sizeof left);
        n = fprintf(f, "%s", left);
        if (n >= HELP_COLUMN - 1) {
            fputc('\n', f);
            n = 0;
        }
        put_wrapped(f, o->help, n, HELP_COLUMN);
    }
}

void cli_print_help(const cli_spec *spec, FILE *f)
{
    const char *p = spec->usage;
    int first = 1;
    while (*p != '\0') {
        const char *e = strchr(p, '\n');
        size_t n = e != NULL ? (size_t)(e - p) : strlen(p);
        fprintf(f, "%s%.*s\n", first ? "usage: " : "       ", (int)n, p);
        first = 0;
        p += n + (e != NULL);
    }
    put_lines(f, spec->description, 0);
    fprintf(f, "\noptions:\n");
    help_options(f, spec->options);
    help_options(f, builtins);
    if (spec->notes != NULL) {
        fputc('\n', f);
        put_lines(f, spec->notes, 0);
    }
    fprintf(f, "\nexit status: ");
    put_lines(f, exit_status_text, 0);
}

/* roff text: backslashes and dashes escaped, a leading dot or quote made
 * harmless, `\n` kept as line ends. */
static void man_text(FILE *f, const char *s)
{
    int bol = 1;
    for (; *s != '\0'; s++) {
        if (bol && (*s == '.' || *s == '\''))
            fputs("\\&", f);
        bol = *s == '\n';
        if (*s == '\\')
            fputs("\\e", f);
        else if (*s == '-')
            fputs("\\-", f);
        else
            fputc(*s, f);
    }
}

/* roff text of one paragraph whose newlines are mere line breaks. */
static void man_joined(FILE *f, const char *s)
{
    const char *p = s;
    while (*p != '\0') {
        size_t n = strcspn(p, "\n");
        char line[512];
        snprintf(line, sizeof line, "%.*s", (int)(n < sizeof line ? n : sizeof line - 1), p);
        man_text(f, line);
        fputc('\n', f);
        p += n + (p[n] == '\n');
    }
}

static void man_paragraphs(FILE *f, const char *text)
{
    const char *p = text;
    while (*p != '\0') {
        const char *e = strstr(p, "\n\n");
        size_t n = e != NULL ? (size_t)(e - p) : strlen(p);
        char *chunk = malloc(n + 1);
        if (chunk == NULL)
            return;
        memcpy(chunk, p, n);
        chunk[n] = '\0';
        fputs(".PP\n", f);
        man_text(f, chunk);
        fputc('\n', f);
        free(chunk);
        p += n;
        while (*p == '\n')
            p++;
    }
}

static void man_options(FILE *f, const cli_opt *o)
{
    for (; o->name != NULL; o++) {
        fputs(".TP\n", f);
        if (o->short_name != 0)
            fprintf(f, "\\fB\\-%c\\fR, ", o->short_name);
        fputs("\\fB\\-\\-", f);
        man_text(f, o->name);
        fputs("\\fR", f);
        if (o->metavar != NULL) {
            fputs(" \\fI", f);
            man_text(f, o->metavar);
            fputs("\\fR", f);
        }
        fputc('\n', f);
        man_joined(f, o->help);
    }
}

static void print_man(const cli_spec *spec)
{
    FILE *f = stdout;
    const char *n;
    fputs(".TH ", f);
    for (n = cli_tool_name; *n != '\0'; n++)
        fputc(*n == '-' ? '-' : toupper((unsigned char)*n), f);
    fprintf(f, " 1 \"\" \"liberd %s\" \"liberd manual\"\n.SH NAME\n", erd_version_string());
    man_text(f, cli_tool_name);
    fputs(" \\- ", f);
    man_text(f, spec->summary);
    fputs("\n.SH SYNOPSIS\n.nf\n", f);
    man_text(f, spec->usage);
    fputs("\n.fi\n.SH DESCRIPTION\n", f);
    man_paragraphs(f, spec->description);
    fputs(".SH OPTIONS\n", f);
    man_options(f, spec->options);
    man_options(f, builtins);
    if (spec->notes != NULL) {
        fputs(".SH NOTES\n", f);
        man_paragraphs(f, spec->notes);
    }
    fputs(".SH \"EXIT STATUS\"\n", f);
    man_paragraphs(f, exit_status_text);
    fputs(".SH \"SEE ALSO\"\n\\fBerd\\-encode\\fR(1), \\fBerd\\-decode\\fR(1), "
          "\\fBerd\\-info\\fR(1), \\fBerd\\-compare\\fR(1), \\fBfile\\fR(1) with "
          "\\fBerd.magic\\fR (installed with liberd).\n",
          f);
}

/* ------------------------------------------------------- value parsers */

int cli_parse_bytes(const char *s, uint64_t *out)
{
    static const struct {
        const char *suffix;
        uint64_t mul;
    } units[] = {{"", 1},          {"B", 1},          {"k", 1000},        {"kB", 1000},
                 {"K", 1000},      {"KB", 1000},      {"M", 1000000},     {"MB", 1000000},
                 {"G", 1000000000}, {"GB", 1000000000}, {"Ki", 1024},       {"KiB", 1024},
                 {"Mi", 1048576},  {"MiB", 1048576},  {"Gi", 1073741824}, {"GiB", 1073741824}};
    char *end;
    double v;
    size_t i;
    if (*s < '0' || *s > '9')
        return -1;
    errno = 0;
    v = strtod(s, &end);
    if (errno != 0 || end == s)
        return -1;
    for (i = 0; i < sizeof units / sizeof units[0]; i++)
        if (strcmp(end, units[i].suffix) == 0) {
            double b = floor(v * (double)units[i].mul + 0.5);
            if (!(b >= 1.0) || b > 1.8e19)
                return -1;
            *out = (uint64_t)b;
            return 0;
        }
    return -1;
}

int cli_parse_limit(cli_limits *l, int bytes, const char *opt, const char *val)
{
    uint64_t v;
    if (cli_parse_bytes(val, &v) != 0) {
        return cli_usage_error(opt, val, "needs a positive %s", bytes ? "number of bytes" : "number");
    }
    if (bytes)
        l->max_bytes = v;
    else
        l->max_pixels = v;
    return 0;
}

void cli_read_options(const cli_limits *l, uint32_t flags, erd_read_options *o)
{
    erd_read_options_init(o);
    o->flags = flags;
    if (l->max_pixels != 0)
        o->max_pixels = l->max_pixels;
    if (l->max_bytes != 0)
        o->max_bytes = l->max_bytes;
}

void cli_decode_limits(const cli_limits *l, erd_decode_limits *d)
{
    erd_decode_limits_init(d);
    if (l->max_pixels != 0)
        d->max_pixels = l->max_pixels;
    if (l->max_bytes != 0)
        d->max_memory = l->max_bytes;
}

int cli_output_name(const char *dir, const char *input, const char *ext, char *out, size_t cap)
{
    const char *base = strrchr(input, '/'), *dot;
    size_t n;
    base = base != NULL ? base + 1 : input;
    if (strcmp(input, "-") == 0 || *base == '\0') {
        cli_error(input, "has no file name to name its output after (use -o)");
        return 1;
    }
    dot = strrchr(base, '.');
    n = dot != NULL && dot != base ? (size_t)(dot - base) : strlen(base);
    if ((size_t)snprintf(out, cap, "%s/%.*s%s", dir, (int)n, base, ext) >= cap) {
        cli_error(input, "output name too long");
        return 1;
    }
    return 0;
}
