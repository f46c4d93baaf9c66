/* The decoder alone: linked against liberd-decoder only, it decodes every
 * golden vector of formats/vectors, renders it, writes the raster as PGM,
 * PPM or PAM (formats/erd.md 9) and
 * checks both the file and the raster against SHA256SUMS. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "erd.h"
#include "sha256.h"

static char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    long len;
    if (f == NULL)
        return NULL;
    if (fseek(f, 0, SEEK_END) == 0 && (len = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0 &&
        (buf = malloc((size_t)len + 1)) != NULL) {
        *n = fread(buf, 1, (size_t)len, f);
        buf[*n] = '\0';
    }
    fclose(f);
    return buf;
}

/* The hash SHA256SUMS lists for `name`, or NULL. */
static const char *listed(const char *sums, const char *name, char out[65])
{
    const char *p = sums;
    size_t nl = strlen(name);
    for (; p != NULL && *p; p = strchr(p, '\n'), p = p ? p + 1 : NULL)
        if (strlen(p) > 66 + nl && strncmp(p + 66, name, nl) == 0 &&
            (p[66 + nl] == '\n' || p[66 + nl] == '\0')) {
            memcpy(out, p, 64);
            out[64] = '\0';
            return out;
        }
    return NULL;
}

static int check_vector(const char *dir, const char *sums, const char *name)
{
    char path[1024], want[65], hex[65], pgmname[160];
    size_t n = 0;
    char *file;
    erd_mesh *mesh = NULL;
    erd_image *img = NULL;
    erd_buffer pgm;
    erd_error err;
    erd_status st;
    int bad = 0;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    file = slurp(path, &n);
    if (file == NULL) {
        printf("FAIL %s: cannot read\n", name);
        return 1;
    }
    tu_sha256_hex(file, n, hex);
    if (strcmp(hex, listed(sums, name, want) ? want : "") != 0) {
        printf("FAIL %s: file hash %s is not the listed one\n", name, hex);
        bad = 1;
    }
    err.message[0] = '\0';
    st = erd_decode(file, n, NULL, NULL, &mesh, &err);
    if (st == ERD_OK)
        st = erd_mesh_render(mesh, &img);
    erd_buffer_init(&pgm, NULL);
    if (st == ERD_OK)
        st = erd_image_write_buffer(img, ERD_FORMAT_PPM, &pgm, &err);
    if (st != ERD_OK) {
        printf("FAIL %s: %s: %s\n", name, erd_status_name(st), err.message);
        bad = 1;
    } else {
        /* formats/erd.md 9: PGM for grey, PPM for RGB, PAM with alpha */
        static const char *const sfx[] = {".pgm", ".pgm", ".pam", ".ppm", ".pam"};
        snprintf(pgmname, sizeof pgmname, "%s%s", name, 
                 sfx[erd_mesh_channels(mesh) <= 4 ? erd_mesh_channels(mesh) : 0]);
        tu_sha256_hex(pgm.data, pgm.size, hex);
        if (strcmp(hex, listed(sums, pgmname, want) ? want : "") != 0) {
            printf("FAIL %s: raster hash %s is not the listed one\n", name, hex);
            bad = 1;
        } else {
            printf("ok   %s: %ux%u, %u bits, %u vertices, %u wedges\n", name,
                   erd_mesh_width(mesh), erd_mesh_height(mesh), erd_mesh_bits(mesh),
                   erd_mesh_vertex_count(mesh), erd_mesh_wedge_count(mesh));
        }
    }
    erd_buffer_free(&pgm);
    erd_image_destroy(img);
    erd_mesh_destroy(mesh);
    free(file);
    return bad;
}

int main(int argc, char **argv)
{
    char path[1024];
    size_t n = 0;
    const char *p;
    char *sums;
    int bad = 0, count = 0;
    if (argc != 2) {
        fprintf(stderr, "usage: decode_vectors FORMATS_VECTORS_DIR\n");
        return 2;
    }
    snprintf(path, sizeof path, "%s/SHA256SUMS", argv[1]);
    sums = slurp(path, &n);
    if (sums == NULL) {
        printf("FAIL: cannot read %s\n", path);
        return 1;
    }
    /* every listed .erd file */
    for (p = sums; p != NULL && *p; p = strchr(p, '\n'), p = p ? p + 1 : NULL) {
        char name[128];
        size_t len = strcspn(p + 66, "\n");
        if (strlen(p) < 66 || len >= sizeof name || len < 5)
            continue;
        memcpy(name, p + 66, len);
        name[len] = '\0';
        if (strcmp(name + len - 4, ".erd") != 0)
            continue;
        bad |= check_vector(argv[1], sums, name);
        count++;
    }
    free(sums);
    printf("%d vectors decoded by liberd-decoder (%s)\n", count, erd_version_string());
    return bad || count == 0;
}
