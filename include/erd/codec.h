/*
 * liberd — the .erd file format: encode a mesh to bytes and decode it back.
 *
 * The normative format is formats/erd.md. A file stores the lattice size and
 * bit depth, the mesh's points, its constrained edges (as polylines) and its
 * wedge values of each of its 1..4 channels (grey, grey+alpha, Y Co Cg, Y Co
 * Cg alpha: mesh.h); no connectivity. The decoder rebuilds the canonical CDT
 * from points and constraints, so decode(encode(mesh)) has the same points,
 * constrained edges and every channel's wedge values, and renders
 * bit-identically.
 *
 * The points other than polyline vertices are stored either as an occupancy
 * map or, for a mesh that remembers the density grid it was dithered from
 * (made with erd_generate_options.ed_grid_block, or decoded from such a
 * file), as that grid plus corrections: the decoder repeats the grid's
 * integer dither. The encoder writes whichever is shorter.
 *
 * Decoding is hardened against hostile input: every count is checked against
 * the caller's erd_decode_limits before anything is allocated for it, every
 * loop is bounded by validated counts, and malformed data gives
 * ERD_E_FORMAT, ERD_E_CHECKSUM, ERD_E_UNSUPPORTED or ERD_E_LIMIT.
 */
#ifndef ERD_CODEC_H
#define ERD_CODEC_H

#include "common.h"
#include "generate.h"
#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Bytes of container overhead: 28-byte header plus the 4-byte CRC-32. */
#define ERD_FILE_OVERHEAD 32u

/* ------------------------------------------------------------ encoding */

/** Options of the encoders. Initialise with erd_encode_options_init(). */
typedef struct erd_encode_options {
    size_t size;         /**< sizeof(erd_encode_options), set by init */
    /** Wedge-value quantiser step, 0..2^bits. With a step s > 1 the file
     *  stores q = floor((z + s/2) / s) and the decoder reconstructs
     *  min(q*s, 2^bits - 1): lossy unless every value is on that grid.
     *  0 (default): the largest step that still stores every value exactly
     *  (1 for arbitrary values; the generator's step for a mesh made with
     *  erd_generate_options.value_step). For a mesh of 3 or 4 channels
     *  this is the step of luma (Y); for 2 or 4, alpha has its own below. */
    uint32_t value_step;
    /** Step of the chroma channels (Co and Cg, one step for both) of a
     *  mesh of 3 or 4 channels, 0..2^bits; ignored for other meshes. 0
     *  (default): the largest step that stores every Co and Cg value
     *  exactly (erd_fit_options.chroma_value_step for a mesh fitted on that
     *  grid). */
    uint32_t chroma_value_step;
    /** Step of the alpha channel of a mesh of 2 or 4 channels, 0..2^bits;
     *  ignored for other meshes. 0 (default): the largest step that stores
     *  every alpha value exactly. */
    uint32_t alpha_value_step;
} erd_encode_options;

/** Fill `o` with the defaults. */
ERD_API void erd_encode_options_init(erd_encode_options *o);

/**
 * Encode `mesh` as a complete .erd file into `out` (initialised with
 * erd_buffer_init; its previous contents are replaced). Every channel of
 * the mesh is stored (formats/erd.md, version 1.2 for more than one); a
 * grey mesh gives the same bytes as before channels existed.
 * @param o options, NULL for defaults
 * @return ERD_OK; ERD_E_INVALID_ARG (NULL mesh/out, bad option);
 *         ERD_E_UNSUPPORTED (a mesh the format cannot hold, e.g. more than
 *         2^32 - 1 payload bytes); ERD_E_NOMEM. `out` is unchanged on error.
 */
ERD_API erd_status erd_encode(const erd_mesh *mesh, const erd_encode_options *o,
                              erd_buffer *out, erd_error *err);

/** erd_encode() written to a file (path "-" is not special here), replaced
 *  only once complete, as erd_image_write_file() does: on any error the old
 *  file is unchanged and nothing partial is left. Adds ERD_E_IO. */
ERD_API erd_status erd_encode_file(const erd_mesh *mesh, const erd_encode_options *o,
                                   const char *path, erd_error *err);

/**
 * Encode only the payload (no signature, header or CRC), for embedding in
 * another container; every channel of the mesh is stored. The decoder must
 * be told width, height, bit depth and, for more than one channel, the
 * channel count (erd_payload_decode, erd_payload_decode_channels). Same
 * return codes as erd_encode().
 */
ERD_API erd_status erd_payload_encode(const erd_mesh *mesh, const erd_encode_options *o,
                                      erd_buffer *out, erd_error *err);

/* -------------------------------------------------------- rate control */

/**
 * Targets of erd_encode_image(). Initialise with erd_rate_options_init(),
 * then set one target (or none).
 */
typedef struct erd_rate_options {
    size_t size;          /**< sizeof(erd_rate_options), set by init */
    /** Size target in bytes (0: none): the file is never larger, and lands
     *  within `tolerance` below it whenever the search finds such a file
     *  (erd_rate_report.target_met). */
    uint64_t max_bytes;
    /** PSNR target in dB (0: none): the smallest file found whose PSNR
     *  (peak 2^bits - 1, of the decoded image) is at least this. */
    double min_psnr;
    /** Window below max_bytes the search stops in, as a fraction of it, in
     *  (0, 1); default 0.03. */
    double tolerance;
    /** Most meshes the search generates, >= 1; default 8 (a size target
     *  takes 2 to 4 on photographs); with effort 1 and the default, 20. */
    uint32_t max_trials;
    /** 0 (default): search the mesh size, with the value step the first
     *  trial predicts for it. 1 (size targets): then also the neighbours
     *  in the parameters whose best value depends on the image (the value
     *  step one up and down, a coarser density grid, fewer polyline
     *  points), each searched to the window, keeping the best PSNR: 0.1 to
     *  1 dB more on some images, for 2 to 3 times the trials. */
    uint32_t effort;
} erd_rate_options;

/** Fill `o` with the defaults: no target, tolerance 0.03, 8 trials. NULL is
 *  a no-op. */
ERD_API void erd_rate_options_init(erd_rate_options *o);

/** What erd_encode_image() found. */
typedef struct erd_rate_report {
    size_t size;          /**< sizeof(erd_rate_report), set by init */
    uint32_t trials;      /**< meshes generated and encoded */
    uint32_t points;      /**< vertices of the result */
    uint32_t value_step;  /**< its wedge-value grid step */
    uint64_t bytes;       /**< its file size */
    double psnr;          /**< its PSNR in dB (+infinity when exact) */
    /** 1 when the target is met: the size within the window below
     *  max_bytes, or the PSNR reached; 0 when the trials ran out with a
     *  smaller file than the window (never a larger one). */
    int target_met;
    /** The generator options of the file: erd_generate() with them (and
     *  erd_encode() with the default options) makes the same bytes. */
    erd_generate_options options;
} erd_rate_report;

/** Zero `r` and set its size. NULL is a no-op. */
ERD_API void erd_rate_report_init(erd_rate_report *r);

/**
 * Encode an image as an .erd file of a target size or quality (rate
 * control, as cwebp -size / -psnr): search the mesh size N, generating the
 * mesh with `go` at each trial N (its value step follows each mesh's own
 * error when go->value_step is 0, so density and value step are searched
 * together; any other option set in `go` is kept) and encoding it. The next
 * N comes from the secant through the last two trials (file size ~ N^beta,
 * PSNR linear in ln N), kept inside the bracket the trials have found.
 * Without a target, the one mesh `go` describes is encoded.
 * @param go generator options (NULL: erd_generate_options_init_codec());
 *        points and density are ignored when there is a target
 * @param ro targets (NULL: none)
 * @param out receives the file (initialised with erd_buffer_init; its
 *        contents are replaced); unchanged on error
 * @param mesh_out optional: receives the mesh of the file (free with
 *        erd_mesh_destroy)
 * @param report optional (set up by erd_rate_report_init)
 * @return ERD_OK; ERD_E_INVALID_ARG (NULL, bad options, both targets);
 *         ERD_E_LIMIT (no file fits in max_bytes, or the PSNR target was
 *         not reached within max_trials; the message says which);
 *         what erd_generate() and erd_encode() return.
 */
ERD_API erd_status erd_encode_image(const erd_image *image, const erd_generate_options *go,
                                    const erd_rate_options *ro, erd_buffer *out,
                                    erd_mesh **mesh_out, erd_rate_report *report,
                                    erd_error *err);

/* ------------------------------------------------------------ decoding */

/** Flag for erd_decode_limits.flags: do not verify the CRC-32 (fuzzing, or
 *  salvaging a damaged file). Everything else is still checked. */
#define ERD_DECODE_IGNORE_CRC 1u

/** Resource limits and flags of the decoders. Initialise with
 *  erd_decode_limits_init(); tighten for untrusted input as needed. */
typedef struct erd_decode_limits {
    size_t size;           /**< sizeof(erd_decode_limits), set by init */
    uint64_t max_pixels;   /**< width*height, default 2^26 */
    uint32_t max_vertices; /**< mesh vertices incl. corners, default 2^22 */
    /** Estimated peak decoder memory in bytes (working arrays plus the
     *  mesh, formats/erd.md "Limits"), default 2^30. */
    uint64_t max_memory;
    uint32_t flags;        /**< ERD_DECODE_* bits, default 0 */
} erd_decode_limits;

/** Fill `l` with the safe defaults above. */
ERD_API void erd_decode_limits_init(erd_decode_limits *l);

/**
 * Decode a complete .erd file from memory.
 * @param data, size the file bytes (not retained)
 * @param limits NULL for the defaults
 * @param alloc allocator for the returned mesh and working memory (NULL:
 *        malloc)
 * @param out receives the mesh (free with erd_mesh_destroy); untouched on
 *        error
 * @return ERD_OK; ERD_E_INVALID_ARG; ERD_E_FORMAT (bad signature, field,
 *         length or payload); ERD_E_CHECKSUM (CRC mismatch);
 *         ERD_E_UNSUPPORTED (unknown major version, critical flag, channel
 *         count, or a colour tag its channel count does not take);
 *         ERD_E_LIMIT (exceeds `limits`); ERD_E_NOMEM. The mesh has the
 *         file's channels (1 grey, 2 grey+alpha, 3 Y Co Cg, 4 with alpha).
 */
ERD_API erd_status erd_decode(const void *data, size_t size,
                              const erd_decode_limits *limits,
                              const erd_allocator *alloc, erd_mesh **out,
                              erd_error *err);

/** erd_decode() of a whole file. Adds ERD_E_IO; a file larger than the
 *  limits allow is refused with ERD_E_LIMIT before it is read. */
ERD_API erd_status erd_decode_file(const char *path, const erd_decode_limits *limits,
                                   const erd_allocator *alloc, erd_mesh **out,
                                   erd_error *err);

/**
 * Decode a headerless payload (as made by erd_payload_encode) for a
 * width x height lattice of `bits`-bit samples. Return codes as erd_decode()
 * (ERD_E_INVALID_ARG for out-of-range width, height or bits).
 */
ERD_API erd_status erd_payload_decode(const void *data, size_t size, uint32_t width,
                                      uint32_t height, uint32_t bits,
                                      const erd_decode_limits *limits,
                                      const erd_allocator *alloc, erd_mesh **out,
                                      erd_error *err);

/**
 * erd_payload_decode() of a payload of `channels` value channels (1..4,
 * meaning as in mesh.h: grey, grey+alpha, Y Co Cg, Y Co Cg alpha), which
 * the embedding format must supply as it does the lattice: a payload
 * carries no channel count. channels 1 is erd_payload_decode(). Return
 * codes as erd_payload_decode() (ERD_E_INVALID_ARG for channels outside
 * 1..4).
 */
ERD_API erd_status erd_payload_decode_channels(const void *data, size_t size, uint32_t width,
                                               uint32_t height, uint32_t bits,
                                               uint32_t channels,
                                               const erd_decode_limits *limits,
                                               const erd_allocator *alloc, erd_mesh **out,
                                               erd_error *err);

/* ---------------------------------------------------------- inspection */

/** What erd_inspect() reports about a file. */
typedef struct erd_file_info {
    size_t size;                 /**< sizeof(erd_file_info), set by the caller */
    uint32_t version_major, version_minor, flags;
    uint32_t width, height, bits, channels;
    uint64_t file_bytes, payload_bytes;
    uint32_t crc_stored, crc_computed;
    uint32_t value_step;
    uint32_t vertices;           /**< corners included */
    uint32_t polylines, closed_polylines;
    uint32_t polyline_segments;  /**< displacements coded */
    uint32_t polyline_vertices;  /**< distinct vertices placed by polylines */
    uint32_t constrained_edges;  /**< of the rebuilt mesh */
    uint32_t triangles, wedges;
    /** Payload bytes spent per section (the coder's position at each
     *  section boundary; approximate to about a byte). */
    uint64_t bytes_params, bytes_polylines, bytes_occupancy, bytes_values;
    /** How the other vertices are stored (bytes_occupancy): 0 an occupancy
     *  map, 1 a density grid of grid_block-pixel cells whose dither the
     *  decoder repeats, then grid_removed dithered sites taken out and
     *  grid_added vertices put in (formats/erd.md 5.3). */
    uint32_t points_mode, grid_block, grid_removed, grid_added;
    /** The header's colour tag: 0 for grey and grey+alpha, 1 for Y, Co, Cg
     *  (3 and 4 channels). */
    uint32_t colour_tag;
    /** Value steps of the chroma channels (Co, Cg) and of alpha; 0 when
     *  the file has no such channel. value_step is that of grey or luma. */
    uint32_t chroma_value_step, alpha_value_step;
    /** Part of bytes_values spent on each channel, in file order (grey or
     *  Y, then Co, Cg and alpha, or grey then alpha; coder positions, as
     *  the other bytes_ fields); 0 past the channel count. */
    uint64_t bytes_values_channel[4];
} erd_file_info;

/**
 * Decode a file fully and describe it. `info->size` must be set to
 * sizeof(erd_file_info); a struct of an older layout (one that ends before a
 * field added later, e.g. points_mode) is filled up to its own size. @param out_mesh optional: receives the decoded
 * mesh (else it is freed). Return codes as erd_decode().
 */
ERD_API erd_status erd_inspect(const void *data, size_t size,
                               const erd_decode_limits *limits,
                               const erd_allocator *alloc, erd_file_info *info,
                               erd_mesh **out_mesh, erd_error *err);

#ifdef __cplusplus
}
#endif

#endif /* ERD_CODEC_H */
