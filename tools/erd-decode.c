/* erd-decode IN.erd -o OUT, or IN.erd... -O DIR: decode .erd files and
 * rasterise them; optionally draw the mesh as SVG and write an error image
 * against the original. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_io.h"

enum {
    O_OUTPUT,
    O_OUTDIR,
    O_FORMAT,
    O_SVG,
    O_SVG_IMAGE,
    O_ERROR_IMAGE,
    O_ERROR_SCALE,
    O_SCALE,
    O_WIDTH,
    O_HEIGHT,
    O_THREADS,
    O_MAXPX,
    O_MAXB
};

static const cli_opt options[] = {
    {"output", 'o', "FILE", O_OUTPUT,
     "the decoded image, in the file's channels (grey, grey+alpha, RGB or\n"
     "RGBA); the format follows the extension (.png, .tif, .tiff, .pgm,\n"
     ".ppm, .pam) unless --format is given; \"-\" and devices such as\n"
     "/dev/null get PGM (PPM or PAM for colour) unless --format is given"},
    {"output-dir", 'O', "DIR", O_OUTDIR,
     "decode each input into DIR, named after the input with the\n"
     "extension of --format (default .png); several inputs: each failure\n"
     "is reported and the others are still decoded"},
    {"format", 'f', "png|tif|pgm|ppm", O_FORMAT,
     "output format, whatever the extension (ppm: P6 for RGB, PAM P7 with\n"
     "alpha, P5 for grey)"},
    {"scale", 's', "F", O_SCALE,
     "render the image F times the mesh's size (F > 0, e.g. 4 or 0.5): the\n"
     "mesh rendered at that resolution (formats/resample.md), its\n"
     "constrained edges sharp at any size"},
    {"width", 0, "W", O_WIDTH,
     "render the image W pixels wide (with --height: that size; alone: the\n"
     "mesh's aspect ratio)"},
    {"height", 0, "H", O_HEIGHT, "render the image H pixels high (see --width)"},
    {"mesh-svg", 0, "F.svg", O_SVG, "draw the triangulation as SVG, constrained edges thick"},
    {"svg-image", 0, NULL, O_SVG_IMAGE,
     "with --mesh-svg: draw it over the decoded image (embedded PNG)"},
    {"error-image", 0, "ORIGINAL F", O_ERROR_IMAGE,
     "write the error image against ORIGINAL to F (darker = larger error,\n"
     "as the paper's Fig. 7); ORIGINAL must have the mesh's size"},
    {"error-scale", 0, "S", O_ERROR_SCALE,
     "with --error-image: error magnification (default 1)"},
    {"threads", 'j', "N", O_THREADS,
     "threads that draw the image (0, the default: every core); the image is\n"
     "the same for every count"},
    CLI_LIMIT_OPTIONS(O_MAXPX, O_MAXB),
    {NULL, 0, NULL, 0, NULL},
};

static const cli_spec spec = {
    "decode ERD triangle-mesh models (.erd files) to images",
    "erd-decode [options] IN.erd [-o OUT [-f png|tif|pgm|ppm] [-s F]]\n"
    "           [--mesh-svg F.svg [--svg-image]]\n"
    "           [--error-image ORIGINAL F [--error-scale S]]\n"
    "erd-decode [options] IN.erd... -O DIR",
    "Decode an .erd file (\"-\": stdin) and write the rasterised image (the\n"
    "bit-exact rasteriser of formats/raster.md), the triangulation as SVG, or the\n"
    "error image against the original; at least one of -o, --mesh-svg and\n"
    "--error-image is needed with one input. --scale, --width and --height render\n"
    "the mesh at another resolution, bit-exactly (formats/resample.md): each\n"
    "output sample takes the value of the face that owns its position, so edges\n"
    "stay sharp where an upscaled image would blur them.\n"
    "\n"
    "Every output is computed first and written to a temporary file in its\n"
    "directory; all are renamed into place only when all were written, so an\n"
    "error, a signal or a full disk leaves no partial file. An output that is the\n"
    "same file as an input is refused before anything is read.",
    options,
    "Options take their value as \"-o x.png\", \"-ox.png\", \"--output x.png\" or\n"
    "\"--output=x.png\"; long names may be shortened to a unique prefix.",
};

typedef struct args {
    const char **inputs;
    int ninputs;
    const char *out, *outdir, *svg, *orig, *errimg;
    double error_scale, scale;
    unsigned long width, height;
    const char *scale_text;
    int have_error_scale, embed, have_fmt;
    unsigned long threads;
    erd_image_format fmt;
    cli_limits lim;
} args;

static int parse_format(const char *s, erd_image_format *fmt)
{
    if (strcmp(s, "png") == 0)
        *fmt = ERD_FORMAT_PNG;
    else if (strcmp(s, "tif") == 0 || strcmp(s, "tiff") == 0)
        *fmt = ERD_FORMAT_TIFF;
    else if (strcmp(s, "pgm") == 0)
        *fmt = ERD_FORMAT_PGM;
    else if (strcmp(s, "ppm") == 0 || strcmp(s, "pam") == 0)
        *fmt = ERD_FORMAT_PPM;
    else
        return -1;
    return 0;
}

static int on_option(void *ud, int id, const char *opt, const char *val, const char *val2)
{
    args *a = ud;
    switch (id) {
    case CLI_OPERAND:
        a->inputs[a->ninputs++] = val;
        return 0;
    case O_OUTPUT:
        a->out = val;
        return 0;
    case O_OUTDIR:
        a->outdir = val;
        return 0;
    case O_FORMAT:
        if (parse_format(val, &a->fmt) != 0) {
            return cli_usage_error(opt, val, "unknown format (png, tif, pgm or ppm)");
        }
        a->have_fmt = 1;
        return 0;
    case O_SVG:
        a->svg = val;
        return 0;
    case O_SVG_IMAGE:
        a->embed = 1;
        return 0;
    case O_ERROR_IMAGE:
        a->orig = val;
        a->errimg = val2;
        return 0;
    case O_ERROR_SCALE:
        if (cli_parse_double(val, &a->error_scale) != 0) {
            return cli_usage_error(opt, val, "needs a non-negative number");
        }
        a->have_error_scale = 1;
        return 0;
    case O_SCALE:
        if (cli_parse_double(val, &a->scale) != 0 || !(a->scale > 0))
            return cli_usage_error(opt, val, "needs a positive number");
        a->scale_text = val;
        return 0;
    case O_WIDTH:
    case O_HEIGHT:
        if (cli_parse_uint(val, 1, ERD_MAX_DIMENSION, id == O_WIDTH ? &a->width : &a->height) != 0)
            return cli_usage_error(opt, val, "needs an integer in 1..%u", ERD_MAX_DIMENSION);
        return 0;
    case O_THREADS:
        if (cli_parse_uint(val, 0, 64, &a->threads) != 0)
            return cli_usage_error(opt, val, "needs 0 (every core) or 1..64");
        return 0;
    case O_MAXPX:
        return cli_parse_limit(&a->lim, 0, opt, val);
    case O_MAXB:
        return cli_parse_limit(&a->lim, 1, opt, val);
    default:
        return 2;
    }
}

/* The output size for a mesh of w x h (formats/resample.md section 5):
 * 0, or 2 after a usage error (a size beyond ERD_MAX_DIMENSION). */
static int output_size(const args *a, uint32_t w, uint32_t h, uint32_t *ow, uint32_t *oh)
{
    double fw = w, fh = h;
    if (a->scale > 0) {
        fw = floor(a->scale * w + 0.5);
        fh = floor(a->scale * h + 0.5);
    } else if (a->width != 0 && a->height != 0) {
        fw = (double)a->width;
        fh = (double)a->height;
    } else if (a->width != 0) {
        fw = (double)a->width;
        fh = floor((double)a->width * h / w + 0.5);
    } else if (a->height != 0) {
        fh = (double)a->height;
        fw = floor((double)a->height * w / h + 0.5);
    }
    fw = fw < 1 ? 1 : fw;
    fh = fh < 1 ? 1 : fh;
    if (fw > ERD_MAX_DIMENSION || fh > ERD_MAX_DIMENSION) {
        char what[96];
        snprintf(what, sizeof what, "%s", a->scale > 0 ? "--scale" : "--width/--height");
        return cli_usage_error(what, a->scale > 0 ? a->scale_text : "",
                               "a %ux%u mesh would be %.0fx%.0f, more than %u a side",
                               (unsigned)w, (unsigned)h, fw, fh, ERD_MAX_DIMENSION);
    }
    *ow = (uint32_t)fw;
    *oh = (uint32_t)fh;
    return 0;
}

/* The format of an image output: --format (when `forced`), else by the
 * extension; "-" and devices get PGM. 0, or 2 after a usage error. */
static int output_format(const char *path, int forced, erd_image_format fmt,
                         erd_image_format *out)
{
    if (forced) {
        *out = fmt;
        return 0;
    }
    if (erd_image_format_from_path(path, out) == ERD_OK)
        return 0;
    if (cli_is_stream(path)) {
        *out = ERD_FORMAT_PGM;
        return 0;
    }
    cli_error(path, "unknown image extension (use .png, .tif, .pgm or .ppm, or --format)");
    return 2;
}

static const char b64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

static void put_base64(cli_buf *f, const uint8_t *p, size_t n)
{
    size_t i;
    for (i = 0; i + 2 < n; i += 3) {
        uint32_t v = (uint32_t)p[i] << 16 | (uint32_t)p[i + 1] << 8 | p[i + 2];
        char q[4] = {b64[v >> 18], b64[(v >> 12) & 63], b64[(v >> 6) & 63], b64[v & 63]};
        cli_buf_append(f, q, 4);
    }
    if (n - i == 1) {
        uint32_t v = (uint32_t)p[i] << 16;
        cli_buf_printf(f, "%c%c==", b64[v >> 18], b64[(v >> 12) & 63]);
    } else if (n - i == 2) {
        uint32_t v = (uint32_t)p[i] << 16 | (uint32_t)p[i + 1] << 8;
        cli_buf_printf(f, "%c%c%c=", b64[v >> 18], b64[(v >> 12) & 63], b64[(v >> 6) & 63]);
    }
}

/* The triangulation as SVG, into f (img: the decoded image to embed, or NULL). */
static void build_svg(cli_buf *f, const erd_mesh *mesh, const erd_image *img)
{
    uint32_t w = erd_mesh_width(mesh), h = erd_mesh_height(mesh), t, nt;
    /* Pixel centres sit at integer coordinates: the view box is offset by 0.5. */
    cli_buf_printf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                      "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\"%u\" height=\"%u\" "
                      "viewBox=\"-0.5 -0.5 %u %u\">\n",
                   (unsigned)w, (unsigned)h, (unsigned)w, (unsigned)h);
    if (img != NULL) {
        erd_buffer png;
        erd_buffer_init(&png, NULL);
        if (erd_image_write_buffer(img, ERD_FORMAT_PNG, &png, NULL) == ERD_OK) {
            cli_buf_printf(f, "<image x=\"-0.5\" y=\"-0.5\" width=\"%u\" height=\"%u\" "
                              "style=\"image-rendering:pixelated\" xlink:href=\"data:image/png;base64,",
                           (unsigned)w, (unsigned)h);
            put_base64(f, png.data, png.size);
            cli_buf_printf(f, "\"/>\n");
        } else {
            f->failed = 1;
        }
        erd_buffer_free(&png);
    }
    cli_buf_printf(f, "<g fill=\"none\" stroke=\"#2060ff\" stroke-width=\"0.35\" "
                      "stroke-linejoin=\"round\">\n");
    nt = erd_mesh_triangle_count(mesh);
    for (t = 0; t < nt; t++) {
        uint32_t v[3];
        int32_t x[3], y[3];
        int k;
        if (erd_mesh_triangle(mesh, t, v, NULL) != ERD_OK)
            continue;
        for (k = 0; k < 3; k++)
            erd_mesh_vertex(mesh, v[k], &x[k], &y[k]);
        cli_buf_printf(f, "<path d=\"M%d %dL%d %dL%d %dZ\"/>\n", x[0], y[0], x[1], y[1], x[2],
                       y[2]);
    }
    cli_buf_printf(f, "</g>\n<g stroke=\"#ff2020\" stroke-width=\"1.6\" stroke-linecap=\"round\">\n");
    {
        uint32_t ne = erd_mesh_constrained_edge_count(mesh), got = 0, i;
        uint32_t *pairs = malloc((size_t)ne * 2 * sizeof *pairs + 8);
        if (pairs == NULL)
            f->failed = 1;
        else if (ne > 0 &&
                 erd_cdt_constrained_edges(erd_mesh_cdt(mesh), pairs, ne, &got) == ERD_OK) {
            for (i = 0; i < got; i++) {
                int32_t ax, ay, bx, by;
                erd_mesh_vertex(mesh, pairs[2 * i], &ax, &ay);
                erd_mesh_vertex(mesh, pairs[2 * i + 1], &bx, &by);
                cli_buf_printf(f, "<line x1=\"%d\" y1=\"%d\" x2=\"%d\" y2=\"%d\"/>\n", ax, ay,
                               bx, by);
            }
        }
        free(pairs);
    }
    cli_buf_printf(f, "</g>\n</svg>\n");
}

/* Encode img in fmt into b; 0 or 1 after printing the error. */
static int encode_image(const erd_image *img, erd_image_format fmt, const char *path,
                        erd_buffer *b)
{
    erd_error err;
    erd_status st;
    err.message[0] = '\0';
    st = erd_image_write_buffer(img, fmt, b, &err);
    return st == ERD_OK ? 0 : cli_status_error(path, st, &err);
}

/* The error image of `img` against the original at a->orig, encoded for
 * a->errimg into b. 0 or 1 after printing the error. */
static int error_image(const args *a, const erd_image *img, erd_buffer *b)
{
    erd_image *o = NULL, *e = NULL;
    erd_read_options ro;
    erd_image_format fmt;
    erd_error err;
    erd_status st;
    uint8_t *data = NULL;
    size_t size = 0;
    int rc;
    output_format(a->errimg, 0, ERD_FORMAT_PGM, &fmt); /* checked before decoding */
    if (fmt == ERD_FORMAT_PGM && erd_image_channels(img) > 1) {
        if (!cli_is_stream(a->errimg)) {
            cli_errorf(a->errimg, "the error image has %u channels; PGM is grey only: use .png, "
                                  ".tif or .ppm", (unsigned)erd_image_channels(img));
            return 1;
        }
        fmt = ERD_FORMAT_PPM;
    }
    /* the original in the mesh's channels: grey meshes compare with luma */
    cli_read_options(&a->lim, erd_image_channels(img) == 1 ? ERD_READ_TO_GREY : 0, &ro);
    if (cli_read_all(a->orig, ro.max_bytes, &data, &size) != 0)
        return 1;
    err.message[0] = '\0';
    st = erd_image_read_memory(data, size, &ro, &o, &err);
    free(data);
    if (st != ERD_OK)
        return cli_status_error(a->orig, st, &err);
    if (erd_image_channels(o) != erd_image_channels(img)) {
        cli_errorf(a->orig, "has %u channels, the mesh %u (encode the original as it is, or with "
                            "--grey for a grey mesh)",
                   (unsigned)erd_image_channels(o), (unsigned)erd_image_channels(img));
        rc = 1;
    } else if (erd_image_width(o) != erd_image_width(img) || erd_image_height(o) != erd_image_height(img)) {
        cli_errorf(a->orig, "sizes differ: %ux%u and %ux%u (the original must have the mesh's size)",
                   (unsigned)erd_image_width(img), (unsigned)erd_image_height(img),
                   (unsigned)erd_image_width(o), (unsigned)erd_image_height(o));
        rc = 1;
    } else if ((st = erd_image_error_map(o, img, a->have_error_scale ? a->error_scale : 1.0,
                                         &e)) != ERD_OK) {
        rc = cli_status_error(a->orig, st, NULL);
    } else {
        rc = encode_image(e, fmt, a->errimg, b);
    }
    erd_image_destroy(o);
    erd_image_destroy(e);
    return rc;
}

/* Decode `in` and write `out` (the image, or NULL) and, for a single input,
 * the SVG and the error image: all computed, then all written. */
static int decode_one(const args *a, const char *in, const char *out, erd_image_format fmt)
{
    erd_decode_limits lim;
    erd_mesh *mesh = NULL;
    erd_image *img = NULL, *scaled = NULL;
    erd_buffer bimg, berr;
    cli_buf svg;
    cli_output outs[CLI_MAX_OUTPUTS];
    erd_error err;
    erd_status st;
    uint8_t *data;
    size_t size;
    int rc = 0, n = 0;

    cli_decode_limits(&a->lim, &lim);
    if (cli_read_all(in, lim.max_memory, &data, &size) != 0)
        return 1;
    err.message[0] = '\0';
    st = erd_decode(data, size, &lim, NULL, &mesh, &err);
    free(data);
    if (st != ERD_OK)
        return cli_status_error(in, st, &err);
    erd_buffer_init(&bimg, NULL);
    erd_buffer_init(&berr, NULL);
    memset(&svg, 0, sizeof svg);
    st = erd_image_create(erd_mesh_width(mesh), erd_mesh_height(mesh), erd_mesh_channels(mesh),
                          erd_mesh_bits(mesh), NULL, &img);
    if (st == ERD_OK) {
        erd_render_options ro;
        erd_render_options_init(&ro);
        ro.threads = (uint32_t)a->threads;
        st = erd_mesh_render_with(mesh, img, &ro);
    }
    if (st != ERD_OK)
        rc = cli_status_error(in, st, NULL);
    if (rc == 0 && out != NULL && (a->scale > 0 || a->width != 0 || a->height != 0)) {
        uint32_t ow = 0, oh = 0;
        rc = output_size(a, erd_mesh_width(mesh), erd_mesh_height(mesh), &ow, &oh);
        if (rc == 0 && (st = erd_mesh_render_scaled(mesh, ow, oh, &scaled)) != ERD_OK)
            rc = cli_status_error(in, st, NULL);
    }
    if (rc == 0 && out != NULL && fmt == ERD_FORMAT_PGM && erd_mesh_channels(mesh) > 1) {
        /* a stream gets the colour format of the PNM family; a .pgm or
         * --format pgm cannot hold colour */
        if (cli_is_stream(out) && !a->have_fmt) {
            fmt = ERD_FORMAT_PPM;
        } else {
            cli_errorf(out, "%s holds %u channels; PGM is grey only: use .png, .tif or .ppm, or "
                            "--format png|tif|ppm",
                       in, (unsigned)erd_mesh_channels(mesh));
            rc = 1;
        }
    }
    if (rc == 0 && out != NULL &&
        (rc = encode_image(scaled != NULL ? scaled : img, fmt, out, &bimg)) == 0) {
        outs[n].path = out;
        outs[n].data = bimg.data;
        outs[n++].size = bimg.size;
    }
    if (rc == 0 && a->svg != NULL) {
        build_svg(&svg, mesh, a->embed ? img : NULL);
        if (svg.failed)
            rc = cli_status_error(a->svg, ERD_E_NOMEM, NULL);
        outs[n].path = a->svg;
        outs[n].data = svg.data;
        outs[n++].size = svg.size;
    }
    if (rc == 0 && a->errimg != NULL && (rc = error_image(a, img, &berr)) == 0) {
        outs[n].path = a->errimg;
        outs[n].data = berr.data;
        outs[n++].size = berr.size;
    }
    if (rc == 0)
        rc = cli_write_outputs(outs, n);
    cli_buf_free(&svg);
    erd_buffer_free(&berr);
    erd_buffer_free(&bimg);
    erd_image_destroy(scaled);
    erd_image_destroy(img);
    erd_mesh_destroy(mesh);
    return rc;
}

/* Usage checks of one run before anything is read: 0 or 2. */
static int check_args(const args *a)
{
    const char *outs[3];
    int n = 0, i, j;
    if (a->ninputs == 0) {
        cli_error(NULL, "expected IN.erd (see --help)");
        return 2;
    }
    if (a->outdir != NULL && (a->out != NULL || a->svg != NULL || a->errimg != NULL)) {
        cli_error("-O", "writes one image per input; -o, --mesh-svg and --error-image take one "
                        "input without -O");
        return 2;
    }
    if (a->outdir == NULL && a->ninputs > 1) {
        cli_error(NULL, "several inputs need -O DIR (see --help)");
        return 2;
    }
    if (a->outdir == NULL && a->out == NULL && a->svg == NULL && a->errimg == NULL) {
        cli_error(NULL, "expected -o OUT, --mesh-svg F.svg or --error-image ORIGINAL F (see --help)");
        return 2;
    }
    if (a->scale > 0 && (a->width != 0 || a->height != 0)) {
        cli_error("--scale", "and --width/--height are exclusive");
        return 2;
    }
    if ((a->scale > 0 || a->width != 0 || a->height != 0) && a->out == NULL && a->outdir == NULL) {
        cli_error(a->scale > 0 ? "--scale" : a->width != 0 ? "--width" : "--height",
                  "sizes the image of -o or -O (the SVG and the error image keep the mesh's)");
        return 2;
    }
    if (a->embed && a->svg == NULL) {
        cli_error("--svg-image", "needs --mesh-svg F.svg");
        return 2;
    }
    if (a->have_error_scale && a->errimg == NULL) {
        cli_error("--error-scale", "needs --error-image ORIGINAL F");
        return 2;
    }
    if (a->out != NULL)
        outs[n++] = a->out;
    if (a->svg != NULL)
        outs[n++] = a->svg;
    if (a->errimg != NULL)
        outs[n++] = a->errimg;
    for (i = 0; i < n; i++)
        for (j = 0; j < i; j++)
            if (strcmp(outs[i], outs[j]) == 0 && !(cli_is_stream(outs[i]) && strcmp(outs[i], "-") != 0)) {
                cli_error(outs[i], "named for two outputs");
                return 2;
            }
    return 0;
}

int main(int argc, char **argv)
{
    args a;
    erd_image_format fmt = ERD_FORMAT_PNG;
    char path[4096];
    int i, rc = 0, prc;

    cli_tool_name = "erd-decode";
    cli_io_init();
    memset(&a, 0, sizeof a);
    a.fmt = ERD_FORMAT_PNG;
    a.inputs = malloc(sizeof *a.inputs * (size_t)(argc > 0 ? argc : 1));
    if (a.inputs == NULL) {
        cli_error(NULL, "out of memory");
        return 1;
    }
    prc = cli_parse(&spec, argc, argv, on_option, &a);
    if (prc >= 0) {
        free(a.inputs);
        return prc;
    }
    prc = check_args(&a);
    if (prc == 0 && a.out != NULL)
        prc = output_format(a.out, a.have_fmt, a.fmt, &fmt);
    if (prc == 0 && a.errimg != NULL) {
        erd_image_format efmt;
        prc = output_format(a.errimg, 0, ERD_FORMAT_PGM, &efmt);
    }
    if (prc == 0 && a.outdir != NULL && cli_check_dir(a.outdir) != 0)
        prc = 1;
    if (prc != 0) {
        free(a.inputs);
        return prc;
    }
    if (a.outdir != NULL)
        fmt = a.fmt;
    for (i = 0; i < a.ninputs; i++) {
        const char *in = a.inputs[i], *out = a.out;
        const char *targets[3];
        int r = 0, t, nt = 0;
        if (a.outdir != NULL) {
            static const char *const ext[] = {"", ".png", ".tif", ".pgm", ".ppm"};
            if (cli_output_name(a.outdir, in, ext[fmt], path, sizeof path) != 0) {
                rc = rc > 1 ? rc : 1;
                continue;
            }
            out = path;
        }
        if (out != NULL)
            targets[nt++] = out;
        if (a.svg != NULL)
            targets[nt++] = a.svg;
        if (a.errimg != NULL)
            targets[nt++] = a.errimg;
        for (t = 0; t < nt && r == 0; t++)
            if (cli_same_file(in, targets[t]) ||
                (a.orig != NULL && cli_same_file(a.orig, targets[t]))) {
                cli_errorf(targets[t], "is an input file itself: refused");
                r = 1;
            }
        if (r == 0)
            r = decode_one(&a, in, out, fmt);
        rc = r > rc ? r : rc;
    }
    free(a.inputs);
    return rc;
}
