/* The library's file writers (erd_image_write_file, erd_encode_file): bytes
 * in memory to a path, through a temporary file renamed on success, so that
 * no error leaves a partial file or destroys the old one. */
#include <string.h>

#include "util/replace_file.h"
#include "util/util.h"

erd_status erdp_write_file(const char *path, const void *data, size_t size, erd_error *err)
{
    erdp_replace r; /* about 8 KiB: the paths live in it, nothing is allocated */
    const char *step = "";
    int e = erdp_replace_write(&r, path, data, size, &step);
    if (e == 0)
        e = erdp_replace_commit(&r, &step);
    if (e != 0)
        return erdp_fail(err, ERD_E_IO, "%s: %s", step, strerror(e));
    return ERD_OK;
}
