/* erd-bench: liberd's benchmarks, one subcommand per part (tools/bench/).
 * Every subcommand prints TSV with a header row. A benchmark is a tool, not a
 * test: it prints figures and asserts nothing about time. */
#include <stdio.h>
#include <string.h>

#include "bench/bench.h"
#include "cli.h"

typedef struct bench_command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
    const char *columns;
} bench_command;

/* One row per subcommand; keep the table sorted by name. */
static const bench_command commands[] = {
    {"cdt", bench_cdt, "CDT construction: liberd vs CGAL 5.5 on the same inputs",
     "case n liberd_s cgal_s speedup bytes_per_vertex cgal_bytes_per_vertex liberd_rate triangles note"},
    {"decode", bench_decode, "Decode + rasterise CPU time of .erd files (best of RUNS)",
     "file width height vertices decode_ms render_ms total_ms runs"},
    {"decoders", bench_decoders,
     "erd-decode vs dwebp, opj_decompress, avifdec at matched file size: whole processes, paired",
     "image codec output bytes runs wall_ms cpu_ms wall_vs_erd cpu_vs_erd"},
    {"encode", bench_encode, "Encode time and peak memory over image size, 1 and T threads",
     "image size pixels points file_bytes psnr peak_bytes bytes_per_pixel seconds_1 seconds_T "
     "threads speedup same"},
    {"raster", bench_raster, "ERD model pixel loops: rasteriser, exact error, wedge-value fits",
     "case pixels vertices seconds mpixels_per_s"},
    {"rd", bench_rd,
     "Rate-distortion: .erd vs JPEG, JPEG 2000, WebP and AVIF at matched file sizes (--color: RGB)",
     "image codec param bytes bpp psnr decode_ms luma_psnr"},
    {"scale", bench_scale, "A mesh rendered at FACTOR x its size vs a bicubic upscale of its 1x image",
     "file width height factor out_width out_height decode_ms render_1x_ms scaled_ms bicubic_ms"},
    {"table2", bench_table2, "Table II of Mostafavian & Adams: PSNR of every method vs the paper",
     "image density_pct n method psnr paper_psnr delta_db seconds cpu_seconds n0 segments note"},
};

static void usage(FILE *f)
{
    size_t i;
    fprintf(f, "usage: erd-bench SUBCOMMAND [options]   (erd-bench SUBCOMMAND --help for details)\n"
               "       erd-bench --help | --version\n"
               "Benchmarks print TSV (tab-separated, one header row) on stdout. Timings use the\n"
               "monotonic clock and are noisy on shared machines.\n\nsubcommands:\n");
    for (i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(f, "  %-10s %s\n  %-10s columns: %s\n", commands[i].name, commands[i].summary, "",
                commands[i].columns);
}

int main(int argc, char **argv)
{
    size_t i;
    cli_tool_name = "erd-bench";
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    if (strcmp(argv[1], "--version") == 0) {
        cli_print_version();
        return 0;
    }
    for (i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (strcmp(argv[1], commands[i].name) == 0)
            return commands[i].run(argc - 1, argv + 1);
    cli_error(argv[1], "unknown subcommand (see erd-bench --help)");
    return 2;
}
