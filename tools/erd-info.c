/* erd-info IN.erd: header fields, counts, bytes per section, bits per vertex. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_io.h"

enum { O_NO_CRC, O_MAXPX, O_MAXB };

static const cli_opt options[] = {
    {"no-crc", 0, NULL, O_NO_CRC, "report a CRC mismatch but decode anyway"},
    CLI_LIMIT_OPTIONS(O_MAXPX, O_MAXB),
    {NULL, 0, NULL, 0, NULL},
};

static const cli_spec spec = {
    "describe ERD triangle-mesh model files (.erd)",
    "erd-info [options] IN.erd...",
    "Decode each .erd file (\"-\": stdin) fully and print, one \"key value\" per line:\n"
    "header fields (the channels' colour model too), counts of the mesh, payload\n"
    "bytes per section and per channel group (about a byte each), bits per vertex\n"
    "and bits per pixel. Files are separated by an empty line; a file that fails\n"
    "is reported and the others are still described.",
    options,
    NULL,
};

typedef struct args {
    const char **inputs;
    int ninputs;
    erd_decode_limits lim;
    cli_limits limits;
    int no_crc;
} args;

static int on_option(void *ud, int id, const char *opt, const char *val, const char *val2)
{
    args *a = ud;
    (void)val2;
    switch (id) {
    case CLI_OPERAND:
        a->inputs[a->ninputs++] = val;
        return 0;
    case O_NO_CRC:
        a->no_crc = 1;
        return 0;
    case O_MAXPX:
        return cli_parse_limit(&a->limits, 0, opt, val);
    case O_MAXB:
        return cli_parse_limit(&a->limits, 1, opt, val);
    default:
        return 2;
    }
}

static int info_one(const char *path, const erd_decode_limits *lim)
{
    /* the colour model each channel count has (formats/erd.md 2) */
    static const char *const models[] = {"?", "grey", "grey+alpha", "RGB(YCoCg)",
                                         "RGBA(YCoCg+alpha)"};
    erd_file_info fi;
    erd_error err;
    erd_status st;
    uint8_t *data;
    size_t size;
    double px;
    if (cli_read_all(path, lim->max_memory, &data, &size) != 0)
        return 1;
    memset(&fi, 0, sizeof fi);
    fi.size = sizeof fi;
    err.message[0] = '\0';
    st = erd_inspect(data, size, lim, NULL, &fi, NULL, &err);
    free(data);
    if (st != ERD_OK)
        return cli_status_error(path, st, &err);
    px = (double)fi.width * fi.height;
    printf("file %s\n", path);
    printf("version %u.%u\nflags 0x%04x\n", (unsigned)fi.version_major,
           (unsigned)fi.version_minor, (unsigned)fi.flags);
    printf("width %u\nheight %u\nbits %u\nchannels %u\n", (unsigned)fi.width,
           (unsigned)fi.height, (unsigned)fi.bits, (unsigned)fi.channels);
    printf("colour_tag %u\ncolour_model %s\n", (unsigned)fi.colour_tag,
           fi.channels <= 4 ? models[fi.channels] : "?");
    printf("file_bytes %llu\npayload_bytes %llu\n", (unsigned long long)fi.file_bytes,
           (unsigned long long)fi.payload_bytes);
    printf("crc %08x%s\n", (unsigned)fi.crc_stored,
           fi.crc_stored == fi.crc_computed ? " ok" : " MISMATCH");
    printf("value_step %u\n", (unsigned)fi.value_step);
    if (fi.chroma_value_step != 0)
        printf("chroma_value_step %u\n", (unsigned)fi.chroma_value_step);
    if (fi.alpha_value_step != 0)
        printf("alpha_value_step %u\n", (unsigned)fi.alpha_value_step);
    printf("vertices %u\npolylines %u\nclosed_polylines %u\n"
           "polyline_segments %u\npolyline_vertices %u\nconstrained_edges %u\n"
           "triangles %u\nwedges %u\n",
           (unsigned)fi.vertices, (unsigned)fi.polylines,
           (unsigned)fi.closed_polylines, (unsigned)fi.polyline_segments,
           (unsigned)fi.polyline_vertices, (unsigned)fi.constrained_edges,
           (unsigned)fi.triangles, (unsigned)fi.wedges);
    printf("points_mode %s\n", fi.points_mode == 1 ? "grid" : "map");
    if (fi.points_mode == 1)
        printf("grid_block %u\ngrid_removed %u\ngrid_added %u\n", (unsigned)fi.grid_block,
               (unsigned)fi.grid_removed, (unsigned)fi.grid_added);
    printf("bytes_header %u\nbytes_params %llu\nbytes_polylines %llu\n"
           "bytes_occupancy %llu\nbytes_values %llu\n", (unsigned)ERD_FILE_OVERHEAD,
           (unsigned long long)fi.bytes_params, (unsigned long long)fi.bytes_polylines,
           (unsigned long long)fi.bytes_occupancy, (unsigned long long)fi.bytes_values);
    /* the values per channel group: grey or luma, chroma (Co + Cg), alpha */
    if (fi.channels > 1) {
        uint64_t chroma = fi.channels >= 3 ? fi.bytes_values_channel[1] + fi.bytes_values_channel[2]
                                           : 0;
        uint64_t alpha = fi.channels == 2   ? fi.bytes_values_channel[1]
                         : fi.channels == 4 ? fi.bytes_values_channel[3]
                                            : 0;
        printf("bytes_values_%s %llu\n", fi.channels >= 3 ? "luma" : "grey",
               (unsigned long long)fi.bytes_values_channel[0]);
        if (fi.channels >= 3)
            printf("bytes_values_chroma %llu\nbytes_values_co %llu\nbytes_values_cg %llu\n",
                   (unsigned long long)chroma, (unsigned long long)fi.bytes_values_channel[1],
                   (unsigned long long)fi.bytes_values_channel[2]);
        if (fi.channels % 2 == 0)
            printf("bytes_values_alpha %llu\n", (unsigned long long)alpha);
    }
    printf("bits_per_vertex %.3f\n", 8.0 * (double)fi.file_bytes / fi.vertices);
    printf("bits_per_vertex_positions %.3f\nbits_per_vertex_values %.3f\n",
           8.0 * (double)(fi.bytes_polylines + fi.bytes_occupancy) / fi.vertices,
           8.0 * (double)fi.bytes_values / fi.vertices);
    printf("bpp %.5f\n", 8.0 * (double)fi.file_bytes / px);
    return 0;
}

int main(int argc, char **argv)
{
    args a;
    int i, rc = 0, prc;
    cli_tool_name = "erd-info";
    cli_io_init();
    memset(&a, 0, sizeof a);
    a.inputs = malloc(sizeof *a.inputs * (size_t)(argc > 0 ? argc : 1));
    if (a.inputs == NULL) {
        cli_error(NULL, "out of memory");
        return 1;
    }
    prc = cli_parse(&spec, argc, argv, on_option, &a);
    if (prc < 0 && a.ninputs == 0) {
        cli_error(NULL, "expected at least one .erd file (see --help)");
        prc = 2;
    }
    if (prc >= 0) {
        free(a.inputs);
        return prc;
    }
    cli_decode_limits(&a.limits, &a.lim);
    if (a.no_crc)
        a.lim.flags |= ERD_DECODE_IGNORE_CRC;
    for (i = 0; i < a.ninputs; i++) {
        if (i > 0)
            printf("\n");
        rc |= info_one(a.inputs[i], &a.lim);
    }
    free(a.inputs);
    return rc;
}
