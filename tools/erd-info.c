/* erd-info IN.erd: header fields, counts, bytes per section, bits per vertex. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_io.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: erd-info IN.erd ...\n"
            "Decode each .erd file (\"-\": stdin) fully and print, one \"key value\" per line:\n"
            "header fields, counts of the mesh, payload bytes per section (about a byte\n"
            "each), bits per vertex and bits per pixel.\n"
            "options: --no-crc (report a CRC mismatch but decode anyway), --help, --version\n"
            "exit status: 0 when every file decoded, 1 otherwise, 2 on a usage error.\n");
}

static int info_one(const char *path, const erd_decode_limits *lim)
{
    erd_file_info fi;
    erd_error err;
    erd_status st;
    uint8_t *data;
    size_t size;
    double px;
    if (cli_read_all(path, &data, &size) != 0)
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
    printf("file_bytes %llu\npayload_bytes %llu\n", (unsigned long long)fi.file_bytes,
           (unsigned long long)fi.payload_bytes);
    printf("crc %08x%s\n", (unsigned)fi.crc_stored,
           fi.crc_stored == fi.crc_computed ? " ok" : " MISMATCH");
    printf("value_step %u\nvertices %u\npolylines %u\nclosed_polylines %u\n"
           "polyline_segments %u\npolyline_vertices %u\nconstrained_edges %u\n"
           "triangles %u\nwedges %u\n",
           (unsigned)fi.value_step, (unsigned)fi.vertices, (unsigned)fi.polylines,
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
    printf("bits_per_vertex %.3f\n", 8.0 * (double)fi.file_bytes / fi.vertices);
    printf("bits_per_vertex_positions %.3f\nbits_per_vertex_values %.3f\n",
           8.0 * (double)(fi.bytes_polylines + fi.bytes_occupancy) / fi.vertices,
           8.0 * (double)fi.bytes_values / fi.vertices);
    printf("bpp %.5f\n", 8.0 * (double)fi.file_bytes / px);
    return 0;
}

int main(int argc, char **argv)
{
    erd_decode_limits lim;
    int i, n = 0, rc = 0, only_files = 0;
    cli_tool_name = "erd-info";
    erd_decode_limits_init(&lim);
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!only_files && strcmp(a, "--help") == 0) {
            usage(stdout);
            return 0;
        } else if (!only_files && strcmp(a, "--version") == 0) {
            cli_print_version();
            return 0;
        } else if (!only_files && strcmp(a, "--no-crc") == 0) {
            lim.flags |= ERD_DECODE_IGNORE_CRC;
        } else if (!only_files && strcmp(a, "--") == 0) {
            only_files = 1;
        } else if (!only_files && a[0] == '-' && a[1] != '\0') {
            cli_error(a, "unknown option (see --help)");
            return 2;
        }
    }
    only_files = 0;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!only_files && strcmp(a, "--") == 0) {
            only_files = 1;
            continue;
        }
        if (!only_files && a[0] == '-' && a[1] != '\0')
            continue;
        if (n++ > 0)
            printf("\n");
        rc |= info_one(a, &lim);
    }
    if (n == 0) {
        cli_error(NULL, "expected at least one .erd file (see --help)");
        return 2;
    }
    return rc;
}
