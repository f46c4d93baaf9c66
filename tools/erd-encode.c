/* erd-encode IN -o OUT.erd: generate the ERD mesh of an image and write it
 * as an .erd file. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "cli_io.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: erd-encode IN -o OUT.erd [-n POINTS | -d DENSITY%%] [--method M] [options]\n"
            "Generate the ERD triangle-mesh model of a grey image (PNG, TIFF or PGM, found\n"
            "by content; \"-\" reads stdin) and write it as an .erd file (\"-\": stdout).\n"
            "options:\n"
            "  -o FILE           output file (required)\n"
            "  -n POINTS         mesh size in vertices, corners included\n"
            "  -d DENSITY        sampling density in percent of the pixels (default 2)\n"
            "  --method M        joint (default: joint least squares), paper (Mostafavian &\n"
            "                    Adams), erded (Tu & Adams)\n"
            "  --step S|auto     wedge-value grid step; the values are fitted on the grid\n"
            "                    (1: every integer); auto (default): the step that gives\n"
            "                    the most quality per byte, from the mesh's own error\n"
            "                    (sqrt(2.4 MSE); 0.2-0.4 dB below exact values, for\n"
            "                    25-45 %% fewer bytes)\n"
            "  --set NAME=VALUE  set a tuning option of the generator, e.g. edge_high=0.06\n"
            "                    or ed_refine_passes=0; repeatable (see --list-options)\n"
            "  --list-options    list the tuning options with their defaults and ranges\n"
            "  --grey            convert colour input to grey instead of refusing it\n"
            "  -v                print points, wedges, bytes, bits per vertex, bpp, PSNR and\n"
            "                    time on stderr\n"
            "  --help, --version\n"
            "exit status: 0 on success, 1 on error, 2 on a usage error.\n");
}

int main(int argc, char **argv)
{
    const char *in = NULL, *out = NULL;
    unsigned long points = 0, step;
    double density = -1;
    erd_generate_options go;
    erd_generate_report gr;
    erd_encode_options eo;
    erd_read_options ro;
    erd_image *img = NULL;
    erd_mesh *mesh = NULL;
    erd_buffer buf;
    erd_error err;
    erd_status st;
    uint8_t *data = NULL;
    size_t size = 0;
    int i, verbose = 0, rc = 1;
    clock_t t0, t1;

    cli_tool_name = "erd-encode";
    erd_generate_options_init_codec(&go); /* quality per byte */
    erd_read_options_init(&ro);
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *val = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--help") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--list-options") == 0) {
            cli_list_generate_options(stdout);
            return 0;
        } else if (strcmp(a, "--version") == 0) {
            cli_print_version();
            return 0;
        } else if (strcmp(a, "-v") == 0) {
            verbose = 1;
        } else if (strcmp(a, "--grey") == 0 || strcmp(a, "--gray") == 0) {
            ro.flags |= ERD_READ_TO_GREY;
        } else if (strcmp(a, "-o") == 0 && val) {
            out = val;
            i++;
        } else if (strcmp(a, "-n") == 0 && val) {
            if (cli_parse_uint(val, 1, 0xFFFFFFFFul, &points) != 0) {
                cli_error(val, "-n needs a positive integer");
                return 2;
            }
            i++;
        } else if (strcmp(a, "-d") == 0 && val) {
            char tmp[64];
            size_t n = strlen(val);
            if (n == 0 || n >= sizeof tmp) {
                cli_error(val, "-d needs a percentage in (0, 100]");
                return 2;
            }
            memcpy(tmp, val, n + 1);
            if (tmp[n - 1] == '%')
                tmp[n - 1] = '\0';
            if (cli_parse_double(tmp, &density) != 0 || !(density > 0) || density > 100) {
                cli_error(val, "-d needs a percentage in (0, 100]");
                return 2;
            }
            i++;
        } else if (strcmp(a, "--method") == 0 && val) {
            if (strcmp(val, "joint") == 0)
                go.method = ERD_METHOD_JOINT;
            else if (strcmp(val, "paper") == 0)
                go.method = ERD_METHOD_PAPER;
            else if (strcmp(val, "erded") == 0)
                go.method = ERD_METHOD_ERDED;
            else {
                cli_error(val, "unknown method (joint, paper or erded)");
                return 2;
            }
            i++;
        } else if (strcmp(a, "--set") == 0 && val) {
            if (cli_set_generate_option(&go, val) != 0)
                return 2;
            i++;
        } else if (strcmp(a, "--step") == 0 && val && strcmp(val, "auto") == 0) {
            go.value_step = 0;
            i++;
        } else if (strcmp(a, "--step") == 0 && val) {
            if (cli_parse_uint(val, 1, 65536, &step) != 0) {
                cli_error(val, "--step needs an integer in 1..65536");
                return 2;
            }
            go.value_step = (uint32_t)step; /* above 2^bits: erd_generate refuses it */
            i++;
        } else if (a[0] == '-' && a[1] != '\0') {
            cli_error(a, "unknown option or missing value (see --help)");
            return 2;
        } else if (in == NULL) {
            in = a;
        } else {
            cli_error(a, "only one input file is allowed");
            return 2;
        }
    }
    if (in == NULL || out == NULL) {
        cli_error(NULL, "expected IN and -o OUT (see --help)");
        return 2;
    }
    if (points > 0 && density > 0) {
        cli_error(NULL, "-n and -d are exclusive");
        return 2;
    }
    if (points > 0)
        go.points = (uint32_t)points;
    else if (density > 0)
        go.density = density / 100.0;
    if (cli_read_all(in, &data, &size) != 0)
        return 1;
    err.message[0] = '\0';
    st = erd_image_read_memory(data, size, &ro, &img, &err);
    free(data);
    if (st != ERD_OK)
        return cli_status_error(in, st, &err);
    t0 = clock();
    erd_generate_report_init(&gr);
    st = erd_generate_with_report(img, &go, &mesh, &gr, &err);
    if (st != ERD_OK) {
        rc = cli_status_error(in, st, &err);
        goto done;
    }
    erd_encode_options_init(&eo); /* value_step 0: the grid's step, found exactly */
    erd_buffer_init(&buf, NULL);
    st = erd_encode(mesh, &eo, &buf, &err);
    t1 = clock();
    if (st != ERD_OK) {
        rc = cli_status_error(out, st, &err);
        goto done;
    }
    rc = cli_write_all(out, buf.data, buf.size);
    if (rc == 0 && verbose) {
        double psnr = 0, pixels = (double)erd_image_width(img) * erd_image_height(img);
        uint32_t nv = erd_mesh_vertex_count(mesh);
        erd_mesh_psnr(mesh, img, &psnr); /* the file stores these values exactly */
        fprintf(stderr,
                "points %u\nwedges %u\nconstrained_edges %u\nvalue_step %lu\nbytes %zu\n"
                "bits_per_vertex %.3f\nbpp %.4f\npsnr %.3f dB\ntime %.3f s\n",
                (unsigned)nv, (unsigned)erd_mesh_wedge_count(mesh),
                (unsigned)erd_mesh_constrained_edge_count(mesh), (unsigned long)gr.value_step,
                buf.size,
                8.0 * (double)buf.size / nv, 8.0 * (double)buf.size / pixels, psnr,
                (double)(t1 - t0) / CLOCKS_PER_SEC);
    }
    erd_buffer_free(&buf);
done:
    erd_mesh_destroy(mesh);
    erd_image_destroy(img);
    return rc;
}
