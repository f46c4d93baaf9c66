/* erd-compare A B: PSNR, MSE and maximum absolute error between two images
 * (A is the reference; both must have the same size and bit depth). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_io.h"

enum { O_GREY, O_MAXPX, O_MAXB };

static const cli_opt options[] = {
    {"grey", 0, NULL, O_GREY, "convert colour input to grey (BT.709 luma) instead of refusing it"},
    CLI_LIMIT_OPTIONS(O_MAXPX, O_MAXB),
    {NULL, 0, NULL, 0, NULL},
};

static const cli_spec spec = {
    "compare two grey images: PSNR, MSE and maximum error",
    "erd-compare [options] A B",
    "Compare image B with the reference image A (PNG, TIFF or PGM, found by content;\n"
    "\"-\" reads one of them from stdin). Both must have the same size and bit depth.\n"
    "Prints one line each:\n"
    "  psnr P dB       peak 2^bits-1; \"inf\" when the images are equal\n"
    "  mse M           mean squared error\n"
    "  max_error E     largest absolute sample difference",
    options,
    NULL,
};

typedef struct args {
    const char *files[2];
    int nfiles;
    uint32_t flags;
    cli_limits lim;
} args;

static int on_option(void *ud, int id, const char *opt, const char *val, const char *val2)
{
    args *a = ud;
    (void)val2;
    switch (id) {
    case CLI_OPERAND:
        if (a->nfiles < 2)
            a->files[a->nfiles] = val;
        a->nfiles++;
        return 0;
    case O_GREY:
        a->flags |= ERD_READ_TO_GREY;
        return 0;
    case O_MAXPX:
        return cli_parse_limit(&a->lim, 0, opt, val);
    case O_MAXB:
        return cli_parse_limit(&a->lim, 1, opt, val);
    default:
        return 2;
    }
}

static int read_image(const args *a, const char *path, erd_image **img)
{
    erd_read_options o;
    erd_error err;
    erd_status st;
    uint8_t *data = NULL;
    size_t size = 0;
    cli_read_options(&a->lim, a->flags, &o);
    if (cli_read_all(path, o.max_bytes, &data, &size) != 0)
        return 1;
    err.message[0] = '\0';
    st = erd_image_read_memory(data, size, &o, img, &err);
    if (st == ERD_E_UNSUPPORTED && !(a->flags & ERD_READ_TO_GREY)) {
        /* Name the option rather than the library flag when colour is
         * the only obstacle. */
        o.flags |= ERD_READ_TO_GREY;
        if (erd_image_read_memory(data, size, &o, img, NULL) == ERD_OK) {
            erd_image_destroy(*img);
            *img = NULL;
            free(data);
            cli_error(path, "colour image (pass --grey to convert it with BT.709 luma)");
            return 1;
        }
    }
    free(data);
    if (st != ERD_OK)
        return cli_status_error(path, st, &err);
    return 0;
}

int main(int argc, char **argv)
{
    args a;
    erd_image *img_a = NULL, *img_b = NULL;
    erd_image_metrics m;
    erd_error err;
    erd_status st;
    int rc;

    cli_tool_name = "erd-compare";
    memset(&a, 0, sizeof a);
    rc = cli_parse(&spec, argc, argv, on_option, &a);
    if (rc >= 0)
        return rc;
    if (a.nfiles != 2) {
        cli_error(NULL, "expected two image files A B (see --help)");
        return 2;
    }
    if (strcmp(a.files[0], "-") == 0 && strcmp(a.files[1], "-") == 0) {
        cli_error("-", "stdin can be only one of A and B");
        return 2;
    }
    rc = read_image(&a, a.files[0], &img_a);
    if (rc == 0)
        rc = read_image(&a, a.files[1], &img_b);
    if (rc == 0) {
        erd_image_metrics_init(&m);
        err.message[0] = '\0';
        st = erd_image_compare(img_a, img_b, &m, &err);
        if (st != ERD_OK) {
            rc = cli_status_error(a.files[1], st, &err);
        } else {
            if (isinf(m.psnr))
                printf("psnr inf dB\n");
            else
                printf("psnr %.2f dB\n", m.psnr);
            printf("mse %.6f\n", m.mse);
            printf("max_error %u\n", (unsigned)m.max_abs_error);
            rc = fflush(stdout) == 0 ? 0 : 1;
        }
    }
    erd_image_destroy(img_b);
    erd_image_destroy(img_a);
    return rc;
}
