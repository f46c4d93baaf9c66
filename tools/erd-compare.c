/* erd-compare A B: PSNR, MSE and maximum absolute error between two images
 * (A is the reference; both must have the same size, channels and bit
 * depth); for colour also the RGB and luma PSNR, with -v each channel's. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_io.h"

enum { O_GREY, O_VERBOSE, O_MAXPX, O_MAXB };

static const cli_opt options[] = {
    {"grey", 0, NULL, O_GREY, "convert colour input to grey (BT.709 luma) and compare that"},
    {"verbose", 'v', NULL, O_VERBOSE, "also print each channel's PSNR, MSE and maximum error"},
    CLI_LIMIT_OPTIONS(O_MAXPX, O_MAXB),
    {NULL, 0, NULL, 0, NULL},
};

static const cli_spec spec = {
    "compare two images: PSNR, MSE and maximum error",
    "erd-compare [options] A B",
    "Compare image B with the reference image A (PNG, TIFF, PGM, PPM or PAM, found\n"
    "by content; \"-\" reads one of them from stdin). Both must have the same size,\n"
    "channels and bit depth. Prints one line each:\n"
    "  psnr P dB       over all samples of all channels (for RGB the mean of the\n"
    "                  channels' MSE); peak 2^bits-1; \"inf\" when equal\n"
    "  mse M           mean squared error\n"
    "  max_error E     largest absolute sample difference\n"
    "and for RGB and RGBA images:\n"
    "  rgb_psnr P dB   of the R, G and B channels (alpha left out)\n"
    "  luma_psnr P dB  of the two images' BT.709 luma (as --grey makes it)\n"
    "With -v, then one line a channel (grey, alpha or r, g, b, alpha):\n"
    "  channel NAME psnr P dB mse M max_error E",
    options,
    NULL,
};

typedef struct args {
    const char *files[2];
    int nfiles;
    uint32_t flags;
    int verbose;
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
    case O_VERBOSE:
        a->verbose = 1;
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
    free(data);
    if (st != ERD_OK)
        return cli_status_error(path, st, &err);
    return 0;
}

static void print_psnr(const char *name, double psnr)
{
    if (isinf(psnr))
        printf("%sinf dB", name);
    else
        printf("%s%.2f dB", name, psnr);
}

static void print_metrics(const erd_image_metrics *m, int verbose)
{
    static const char *const names[5][4] = {{"", "", "", ""},
                                            {"grey", "", "", ""},
                                            {"grey", "alpha", "", ""},
                                            {"r", "g", "b", ""},
                                            {"r", "g", "b", "alpha"}};
    uint32_t c;
    print_psnr("psnr ", m->psnr);
    printf("\nmse %.6f\nmax_error %u\n", m->mse, (unsigned)m->max_abs_error);
    if (m->channels >= 3) {
        print_psnr("rgb_psnr ", m->colour_psnr);
        print_psnr("\nluma_psnr ", m->luma_psnr);
        printf("\n");
    }
    for (c = 0; verbose && c < m->channels && c < 4; c++) {
        printf("channel %s ", names[m->channels][c]);
        print_psnr("psnr ", m->channel_psnr[c]);
        printf(" mse %.6f max_error %u\n", m->channel_mse[c],
               (unsigned)m->channel_max_abs_error[c]);
    }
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
            print_metrics(&m, a.verbose);
            rc = fflush(stdout) == 0 ? 0 : 1;
        }
    }
    erd_image_destroy(img_b);
    erd_image_destroy(img_a);
    return rc;
}
