#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "cli_io.h"
#include "util/replace_file.h"

/* The outputs being written. The handler reads them: each slot's tmp is
 * complete whenever its armed flag is set (replace_file.h). */
static erdp_replace slots[CLI_MAX_OUTPUTS];

static void on_signal(int sig)
{
    int i;
    for (i = 0; i < CLI_MAX_OUTPUTS; i++)
        if (slots[i].armed && !slots[i].direct)
            unlink(slots[i].tmp); /* async-signal-safe */
    signal(sig, SIG_DFL);
    raise(sig);
}

void cli_io_init(void)
{
    static const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
    struct sigaction sa;
    size_t i;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    for (i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
        struct sigaction old;
        /* keep a signal the caller ignores ignored (nohup) */
        if (sigaction(sigs[i], NULL, &old) == 0 && old.sa_handler == SIG_IGN)
            continue;
        sigaction(sigs[i], &sa, NULL);
    }
    signal(SIGXFSZ, SIG_IGN); /* a file size limit fails the write (EFBIG) instead */
}

int cli_read_all(const char *path, uint64_t limit, uint8_t **data, size_t *size)
{
    int is_std = strcmp(path, "-") == 0;
    FILE *f = is_std ? stdin : fopen(path, "rb");
    size_t cap = 1 << 16, n = 0;
    struct stat st;
    uint8_t *buf;
    if (f == NULL) {
        cli_error(path, strerror(errno));
        return 1;
    }
    if (fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
        cli_error(path, strerror(EISDIR));
        if (!is_std)
            fclose(f);
        return 1;
    }
    buf = malloc(cap);
    while (buf != NULL) {
        size_t got = fread(buf + n, 1, cap - n, f);
        n += got;
        if ((uint64_t)n > limit)
            break;
        if (n < cap)
            break;
        if (cap > ((size_t)-1) / 2) {
            free(buf);
            buf = NULL;
            break;
        }
        {
            uint8_t *nb = realloc(buf, cap * 2);
            if (nb == NULL) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = nb;
            cap *= 2;
        }
    }
    if (buf == NULL || ferror(f) || (uint64_t)n > limit) {
        char msg[96];
        if (buf == NULL)
            snprintf(msg, sizeof msg, "out of memory");
        else if ((uint64_t)n > limit)
            snprintf(msg, sizeof msg, "larger than %llu bytes (see --max-bytes)",
                     (unsigned long long)limit);
        else
            snprintf(msg, sizeof msg, "%s", strerror(errno ? errno : EIO));
        cli_error(path, msg);
        free(buf);
        if (!is_std)
            fclose(f);
        return 1;
    }
    if (!is_std)
        fclose(f);
    *data = buf;
    *size = n;
    return 0;
}

static int write_stdout(const void *data, size_t size)
{
    int bad = fwrite(data, 1, size, stdout) != size;
    bad |= fflush(stdout) != 0;
    if (bad) {
        cli_error("-", strerror(errno ? errno : EIO));
        return 1;
    }
    return 0;
}

static void report(const char *path, const char *step, int e)
{
    char msg[256];
    snprintf(msg, sizeof msg, "%s: %s", step, strerror(e));
    cli_error(path, msg);
}

int cli_write_outputs(const cli_output *outputs, int n)
{
    const char *step = "";
    int i, k, e = 0;
    if (n > CLI_MAX_OUTPUTS)
        n = CLI_MAX_OUTPUTS;
    for (i = 0; i < n && e == 0; i++)
        if (strcmp(outputs[i].path, "-") != 0) {
            e = erdp_replace_write(&slots[i], outputs[i].path, outputs[i].data, outputs[i].size,
                                   &step);
            if (e != 0)
                report(outputs[i].path, step, e);
        }
    if (e != 0) {
        for (k = 0; k < i; k++)
            erdp_replace_abort(&slots[k]);
        return 1;
    }
    /* All written: stdout gets its bytes now, then every file its name. */
    for (i = 0; i < n && e == 0; i++)
        if (strcmp(outputs[i].path, "-") == 0 && write_stdout(outputs[i].data, outputs[i].size))
            e = -1;
    for (i = 0; i < n; i++) {
        if (strcmp(outputs[i].path, "-") == 0)
            continue;
        if (e != 0) {
            erdp_replace_abort(&slots[i]);
        } else if ((e = erdp_replace_commit(&slots[i], &step)) != 0) {
            report(outputs[i].path, step, e);
        }
    }
    return e != 0;
}

int cli_write_all(const char *path, const void *data, size_t size)
{
    cli_output o;
    o.path = path;
    o.data = data;
    o.size = size;
    return cli_write_outputs(&o, 1);
}

int cli_same_file(const char *input, const char *output)
{
    struct stat a, b;
    int ra = strcmp(input, "-") == 0 ? fstat(STDIN_FILENO, &a) : stat(input, &a);
    int rb = strcmp(output, "-") == 0 ? fstat(STDOUT_FILENO, &b) : stat(output, &b);
    return ra == 0 && rb == 0 && S_ISREG(a.st_mode) && S_ISREG(b.st_mode) &&
           a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

int cli_is_stream(const char *path)
{
    struct stat st;
    if (strcmp(path, "-") == 0)
        return 1;
    return stat(path, &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

int cli_check_dir(const char *dir)
{
    struct stat st;
    if (stat(dir, &st) != 0) {
        cli_error(dir, strerror(errno));
        return 1;
    }
    if (!S_ISDIR(st.st_mode)) {
        cli_error(dir, strerror(ENOTDIR));
        return 1;
    }
    return 0;
}

static int buf_reserve(cli_buf *b, size_t extra)
{
    size_t cap = b->cap ? b->cap : 4096;
    char *nd;
    if (b->failed || extra > ((size_t)-1) / 2 - b->size) {
        b->failed = 1;
        return -1;
    }
    if (b->size + extra <= b->cap)
        return 0;
    while (cap < b->size + extra)
        cap *= 2;
    nd = realloc(b->data, cap);
    if (nd == NULL) {
        b->failed = 1;
        return -1;
    }
    b->data = nd;
    b->cap = cap;
    return 0;
}

void cli_buf_append(cli_buf *b, const void *data, size_t n)
{
    if (n > 0 && buf_reserve(b, n) == 0) {
        memcpy(b->data + b->size, data, n);
        b->size += n;
    }
}

void cli_buf_printf(cli_buf *b, const char *fmt, ...)
{
    va_list ap;
    int k;
    char small[256];
    va_start(ap, fmt);
    k = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (k < 0) {
        b->failed = 1;
        return;
    }
    if ((size_t)k < sizeof small) {
        cli_buf_append(b, small, (size_t)k);
        return;
    }
    if (buf_reserve(b, (size_t)k + 1) != 0)
        return;
    va_start(ap, fmt);
    vsnprintf(b->data + b->size, (size_t)k + 1, fmt, ap);
    va_end(ap);
    b->size += (size_t)k;
}

void cli_buf_free(cli_buf *b)
{
    free(b->data);
    memset(b, 0, sizeof *b);
}
