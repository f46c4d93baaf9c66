/*
 * A plain C99 program built against the *installed* liberd (header and
 * library found through pkg-config only; see install_consumer.py). It checks
 * that the run-time version matches the installed header and the project
 * version, and that an image and a CDT created through a counting allocator
 * give every byte back.
 *
 * Usage: consumer EXPECTED_VERSION. Exit 0 on success; prints the reason
 * otherwise.
 */
#include <erd.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct counter {
    long live;   /* blocks currently allocated */
    long total;  /* blocks ever allocated */
} counter;

static void *count_alloc(void *ud, size_t size)
{
    counter *c = (counter *)ud;
    void *p = malloc(size ? size : 1);
    if (p) {
        c->live++;
        c->total++;
    }
    return p;
}

static void *count_realloc(void *ud, void *ptr, size_t size)
{
    counter *c = (counter *)ud;
    void *p = realloc(ptr, size ? size : 1);
    if (p && !ptr) {
        c->live++;
        c->total++;
    }
    return p;
}

static void count_free(void *ud, void *ptr)
{
    counter *c = (counter *)ud;
    if (ptr)
        c->live--;
    free(ptr);
}

static int fail(const char *what, erd_status st)
{
    printf("FAIL: %s: %s (%s)\n", what, erd_status_name(st), erd_status_string(st));
    return 1;
}

int main(int argc, char **argv)
{
    counter cnt = {0, 0};
    erd_allocator a;
    erd_image *img = NULL;
    erd_cdt *cdt = NULL;
    erd_status st;
    erd_error err;
    uint32_t v0 = 0, v1 = 0;

    if (argc != 2) {
        printf("usage: consumer EXPECTED_VERSION\n");
        return 2;
    }
    if (strcmp(erd_version_string(), ERD_VERSION_STRING) != 0 ||
        strcmp(erd_version_string(), argv[1]) != 0) {
        printf("FAIL: library version \"%s\", installed header \"%s\", project \"%s\"\n",
               erd_version_string(), ERD_VERSION_STRING, argv[1]);
        return 1;
    }
    {
        /* The three places that spell the version must agree. */
        char parts[32];
        sprintf(parts, "%d.%d.%d", ERD_VERSION_MAJOR, ERD_VERSION_MINOR, ERD_VERSION_PATCH);
        if (strcmp(parts, ERD_VERSION_STRING) != 0) {
            printf("FAIL: ERD_VERSION_MAJOR.MINOR.PATCH is %s, ERD_VERSION_STRING \"%s\"\n",
                   parts, ERD_VERSION_STRING);
            return 1;
        }
    }
    if (erd_version_number() != (uint32_t)ERD_VERSION_NUMBER) {
        printf("FAIL: erd_version_number() %u != ERD_VERSION_NUMBER %u\n",
               (unsigned)erd_version_number(), (unsigned)ERD_VERSION_NUMBER);
        return 1;
    }

    a.alloc = count_alloc;
    a.realloc = count_realloc;
    a.free = count_free;
    a.ud = &cnt;

    st = erd_image_create(17, 9, 1, 12, &a, &img);
    if (st != ERD_OK)
        return fail("erd_image_create", st);
    erd_image_data(img)[3 * 17 + 5] = 4095;
    if (erd_image_width(img) != 17 || erd_image_max_value(img) != 4095)
        return fail("erd_image accessors", ERD_E_INTERNAL);
    erd_image_destroy(img);

    st = erd_cdt_create(64, 48, &a, &cdt);
    if (st != ERD_OK)
        return fail("erd_cdt_create", st);
    err.message[0] = '\0';
    if ((st = erd_cdt_insert_point(cdt, 10, 10, ERD_NONE, &v0)) != ERD_OK)
        return fail("erd_cdt_insert_point", st);
    if ((st = erd_cdt_insert_point(cdt, 50, 30, ERD_NONE, &v1)) != ERD_OK)
        return fail("erd_cdt_insert_point", st);
    if ((st = erd_cdt_insert_constraint(cdt, v0, v1)) != ERD_OK)
        return fail("erd_cdt_insert_constraint", st);
    if ((st = erd_cdt_validate(cdt, &err)) != ERD_OK) {
        printf("FAIL: erd_cdt_validate: %s\n", err.message);
        return 1;
    }
    if (erd_cdt_vertex_count(cdt) != 6 || erd_cdt_constrained_edge_count(cdt) != 1) {
        printf("FAIL: %u vertices, %u constrained edges (want 6, 1)\n",
               (unsigned)erd_cdt_vertex_count(cdt),
               (unsigned)erd_cdt_constrained_edge_count(cdt));
        return 1;
    }
    erd_cdt_destroy(cdt);
    erd_cdt_destroy(NULL);
    erd_image_destroy(NULL);

    if (cnt.total == 0) {
        printf("FAIL: the allocator was never used\n");
        return 1;
    }
    if (cnt.live != 0) {
        printf("FAIL: %ld of %ld blocks leaked\n", cnt.live, cnt.total);
        return 1;
    }
    printf("liberd %s: image and CDT made %ld allocations, all freed\n",
           erd_version_string(), cnt.total);
    return 0;
}
