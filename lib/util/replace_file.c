/* Replacing a file through a temporary file and rename (replace_file.h). */
#if !defined(_WIN32)
#define _XOPEN_SOURCE 700 /* POSIX 2008 with realpath and fchmod */
#endif

#include "replace_file.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#if !defined(_WIN32)

#include <fcntl.h>
#include <limits.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

/* Attempts at a fresh temporary name before giving up (names collide only
 * with leftovers of a killed process that had the same pid). */
#define MAX_ATTEMPTS 64
/* Longest file name component of the temporary file's name taken from the
 * target's, so that the whole component stays below NAME_MAX (255). */
#define MAX_BASE 200

static uint64_t mix64(uint64_t x)
{
    x ^= x >> 30;
    x *= UINT64_C(0xbf58476d1ce4e5b9);
    x ^= x >> 27;
    x *= UINT64_C(0x94d049bb133111eb);
    return x ^ (x >> 31);
}

/* r->target: `path`, or the file a symbolic link at `path` points to. */
static int resolve(erdp_replace *r, const char *path)
{
    size_t n = strlen(path);
#ifdef PATH_MAX
    struct stat lst;
    if (lstat(path, &lst) == 0 && S_ISLNK(lst.st_mode)) {
        char buf[PATH_MAX];
        if (realpath(path, buf) != NULL) {
            n = strlen(buf);
            if (n >= sizeof r->target)
                return ENAMETOOLONG;
            memcpy(r->target, buf, n + 1);
            return 0;
        }
        /* a dangling link: replaced itself, as a missing file is created */
    }
#endif
    if (n >= sizeof r->target)
        return ENAMETOOLONG;
    memcpy(r->target, path, n + 1);
    return 0;
}

static int write_all(int fd, const void *data, size_t size)
{
    const unsigned char *p = data;
    while (size > 0) {
        ssize_t k = write(fd, p, size);
        if (k < 0) {
            if (errno == EINTR)
                continue;
            return errno;
        }
        p += k;
        size -= (size_t)k;
    }
    return 0;
}

/* A fresh name for attempt `attempt`: ".BASE.XXXXXXXXXXXXXXXX.tmp" in the
 * target's directory. */
static void temp_name(erdp_replace *r, unsigned attempt)
{
    const char *slash = strrchr(r->target, '/');
    size_t dirlen = slash != NULL ? (size_t)(slash - r->target) + 1 : 0;
    const char *base = r->target + dirlen;
    size_t baselen = strlen(base);
    uint64_t x = (uint64_t)getpid() * UINT64_C(0x9e3779b97f4a7c15);
    x ^= mix64((uint64_t)time(NULL) ^ ((uint64_t)(uintptr_t)r << 12) ^ (uint64_t)clock());
    x = mix64(x + attempt * UINT64_C(0xd1b54a32d192ed03));
    if (baselen > MAX_BASE)
        baselen = MAX_BASE;
    memcpy(r->tmp, r->target, dirlen);
    snprintf(r->tmp + dirlen, sizeof r->tmp - dirlen, ".%.*s.%016llx.tmp", (int)baselen, base,
             (unsigned long long)x);
}

int erdp_replace_write(erdp_replace *r, const char *path, const void *data, size_t size,
                       const char **step)
{
    struct stat st;
    int fd = -1, e, exists;
    unsigned attempt;
    r->armed = 0;
    r->direct = 0;
    r->tmp[0] = '\0';
    *step = "cannot create";
    if ((e = resolve(r, path)) != 0)
        return e;
    exists = stat(r->target, &st) == 0;
    if (!exists && errno != ENOENT)
        return errno;
    if (exists && S_ISDIR(st.st_mode))
        return EISDIR;
    if (exists && !S_ISREG(st.st_mode)) {
        /* A device, FIFO or socket: nothing to rename over; written in place. */
        r->direct = 1;
        fd = open(r->target, O_WRONLY);
        if (fd < 0)
            return errno;
        *step = "write error";
        e = write_all(fd, data, size);
        if (close(fd) != 0 && e == 0)
            e = errno;
        return e;
    }
    for (attempt = 0; attempt < MAX_ATTEMPTS; attempt++) {
        temp_name(r, attempt);
        r->armed = 1; /* before the file exists: a signal may come at any time */
        fd = open(r->tmp, O_WRONLY | O_CREAT | O_EXCL, 0666);
        if (fd >= 0)
            break;
        e = errno;
        r->armed = 0;
        if (e != EEXIST)
            return e;
    }
    if (fd < 0)
        return EEXIST;
    if (exists)
        (void)fchmod(fd, st.st_mode & 07777); /* best effort: keep the old file's mode */
    *step = "write error";
    e = write_all(fd, data, size);
    /* On disk before the rename, so that a crash leaves the old file or the
     * new one, never an empty one. Some file systems cannot sync: fine. */
    if (e == 0 && fsync(fd) != 0 && errno != EINVAL && errno != EROFS)
        e = errno;
    if (close(fd) != 0 && e == 0)
        e = errno;
    if (e != 0)
        erdp_replace_abort(r);
    return e;
}

int erdp_replace_commit(erdp_replace *r, const char **step)
{
    int e;
    if (r->direct || !r->armed)
        return 0;
    if (rename(r->tmp, r->target) != 0) {
        e = errno;
        *step = "cannot replace";
        erdp_replace_abort(r);
        return e;
    }
    r->armed = 0;
    return 0;
}

void erdp_replace_abort(erdp_replace *r)
{
    if (r->armed && !r->direct)
        (void)unlink(r->tmp);
    r->armed = 0;
}

#else /* _WIN32: stdio only (untested by this project's CI) */

int erdp_replace_write(erdp_replace *r, const char *path, const void *data, size_t size,
                       const char **step)
{
    size_t n = strlen(path);
    FILE *f;
    int bad;
    r->armed = 0;
    r->direct = 0;
    *step = "cannot create";
    if (n >= sizeof r->target)
        return ENAMETOOLONG;
    memcpy(r->target, path, n + 1);
    snprintf(r->tmp, sizeof r->tmp, "%s.tmp", path);
    r->armed = 1;
    f = fopen(r->tmp, "wb");
    if (f == NULL) {
        r->armed = 0;
        return errno ? errno : EIO;
    }
    *step = "write error";
    bad = size > 0 && fwrite(data, 1, size, f) != size;
    bad |= fclose(f) != 0;
    if (bad) {
        erdp_replace_abort(r);
        return errno ? errno : EIO;
    }
    return 0;
}

int erdp_replace_commit(erdp_replace *r, const char **step)
{
    if (!r->armed)
        return 0;
    remove(r->target); /* Windows' rename does not replace */
    if (rename(r->tmp, r->target) != 0) {
        *step = "cannot replace";
        erdp_replace_abort(r);
        return errno ? errno : EIO;
    }
    r->armed = 0;
    return 0;
}

void erdp_replace_abort(erdp_replace *r)
{
    if (r->armed)
        remove(r->tmp);
    r->armed = 0;
}

#endif
