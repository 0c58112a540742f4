/* povcodec's C interface: the direction schemes of a photon map and the trailer, for a renderer
 * that is not built as C++23 (POV-Ray 3.7 compiles as gnu++17 with its own flags and Boost).
 * Plain C declarations over <stdint.h> and <stddef.h>; the implementation is c_api.cpp in
 * povcodec::core, which calls the same codec, trailer and reader code as the povcodec tool (one
 * implementation of each scheme). Link povcodec::core and its libraries (zlib, ISA-L) with a C++
 * linker.
 *
 * Conventions (codec.h): Y is the pole, longitude runs from +X toward +Z, and a photon's
 * direction points from where it landed back toward where it came from.
 *
 * A photon record is 20 bytes; its direction is in bytes 17-19 (photon_map.h), passed here as
 * `bytes` = the record's byte 17 onwards:
 *   POVCODEC_LEGACY  bytes[0] = signed char theta, bytes[1] = signed char phi, bytes[2] is not
 *                    touched (POV-Ray's padding)
 *   POVCODEC_FS264, POVCODEC_TUNED16
 *                    bytes[0] = 0, bytes[1..2] = the 16-bit code, little-endian
 *   POVCODEC_OCT24   bytes[0..2] = the 24-bit code, little-endian (byte 19 is POV-Ray's padding)
 * The layouts are povcodec's scheme table (format/scheme.h, CodeLayout), which these functions
 * read, so a renderer that goes through them needs no change for a new scheme.
 *
 * Every function is thread-safe; the codec tables are built on first use. Any int is a valid
 * scheme argument: an unknown id is reported (-1, NULL or 0 as stated), never undefined
 * behaviour. Pointers must be valid unless NULL is allowed below. */
#ifndef POVCODEC_C_API_H
#define POVCODEC_C_API_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The version of this interface: POVCODEC_ABI_VERSION is the header's, povcodec_abi_version()
 * the library's; a renderer built against one header and linked against another library can
 * compare them. 2: povcodec_encode returns POVCODEC_NO_CODE for an unknown scheme (1 returned
 * 0, a valid code). */
#define POVCODEC_ABI_VERSION 2
int povcodec_abi_version(void);

/* Direction scheme ids, as stored in the trailer. */
enum {
  POVCODEC_LEGACY = 0,  /* POV-Ray 3.7's two truncated angle bytes */
  POVCODEC_FS264 = 1,   /* FS264 (POV-Ray task 264), nearest encoder */
  POVCODEC_TUNED16 = 2, /* povcodec's tuned 16-bit ring table, nearest encoder */
  POVCODEC_OCT24 = 3    /* octahedral 12:12 in 24 bits, round to nearest */
};

/* The id of a scheme name (as povcodec_scheme_name spells it, in any case: "FS264" is fs264),
 * or -1 for any other string or NULL. */
int povcodec_scheme_id(const char* name);

/* The name of a scheme id, or NULL when the id is unknown. */
const char* povcodec_scheme_name(int scheme);

/* Every scheme name, quoted, in id order, for an error message: "legacy", "fs264", ... or the
 * last. */
const char* povcodec_scheme_choices(void);

/* Encodes a direction (any finite non-zero vector; unit length not required) with a scheme.
 * NaN, infinite or zero input gives the scheme's documented invalid-input code (codec.h).
 * Returns the code (legacy: (uint8 theta) << 8 | (uint8 phi)), or POVCODEC_NO_CODE for an
 * unknown scheme: no scheme's code is that large (codes have at most 24 bits). */
#define POVCODEC_NO_CODE 0xffffffffu
uint32_t povcodec_encode(int scheme, double x, double y, double z);

/* Decodes a code to a unit vector (legacy: POV-Ray's own edge decode). Returns 0, or -1 for an
 * unknown scheme (out is then set to +X). */
int povcodec_decode(int scheme, uint32_t code, double out[3]);

/* Writes a code into a record's direction bytes (see above) / reads it back. Unknown scheme:
 * put writes nothing and returns -1; get returns 0. */
int povcodec_put_direction(int scheme, uint32_t code, unsigned char bytes[3]);
uint32_t povcodec_get_direction(int scheme, const unsigned char bytes[3]);

/* What a renderer calls per photon: encode and put, get and decode. Return 0, -1 for an
 * unknown scheme (encode then writes nothing; decode sets out to +X). */
int povcodec_encode_direction(int scheme, double x, double y, double z, unsigned char bytes[3]);
int povcodec_decode_direction(int scheme, const unsigned char bytes[3], double out[3]);

/* For the 16-bit schemes (FS264, tuned16): every code's unit vector as povcodec_decode_direction
 * gives it, x, y, z as floats (the values are floats: the same doubles once converted), 3 * 65536
 * floats indexed by 3 * povcodec_code16(bytes). Built on the first call (768 KiB a scheme), never
 * freed. NULL for any other scheme, or when the memory is not there. For a renderer's gather,
 * which decodes every photon it uses: a load instead of a call. */
const float* povcodec_decode_table(int scheme);

/* The 16-bit code in a record's direction bytes (FS264, tuned16: see the layout above). */
static inline uint32_t povcodec_code16(const unsigned char bytes[3]) {
  return (uint32_t)bytes[1] | (uint32_t)bytes[2] << 8;
}

/* Encodes n directions at once: xyz holds 3n doubles (x, y, z of each direction), and the code
 * of direction i goes into bytes[i] (its record's byte 17 onwards, as above). The same bytes as
 * n calls of povcodec_encode_direction, but the 16-bit ring codes (FS264, tuned16) run their
 * batch kernel, four directions at a time with AVX2 where the CPU has it: about a quarter of
 * the single call's time a direction. For a renderer that can hold back a few stored photons'
 * directions before encoding them. Returns 0, or -1 for an unknown scheme (nothing written). */
int povcodec_encode_directions(int scheme, size_t n, const double* xyz,
                               unsigned char* const* bytes);

/* zlib's CRC-32 of size bytes, continued from crc (start with 0). */
uint32_t povcodec_crc32(uint32_t crc, const void* data, size_t size);

/* povcodec's 32-byte trailer (trailer.h) for a map in `scheme` whose bytes before the trailer
 * have CRC-32 body_crc, written in the byte order big_endian (0: little, else big). Append it
 * after the media section. Returns 0, or -1 for an unknown scheme. (POV-Ray writes legacy maps
 * without one; `povcodec convert --to legacy` adds one.) */
#define POVCODEC_TRAILER_BYTES 32
int povcodec_trailer(int scheme, uint32_t body_crc, int big_endian,
                     unsigned char out[POVCODEC_TRAILER_BYTES]);

/* What povcodec_check_map found in a map. */
struct povcodec_map_facts {
  int scheme;             /* the trailer's scheme, POVCODEC_LEGACY without a trailer */
  int has_trailer;        /* 1 when the map ends with povcodec's trailer */
  int big_endian;         /* the map's byte order (from its counts): 0 little, 1 big */
  uint64_t surface_count; /* surface photons */
  uint64_t media_count;   /* media photons */
};

/* Reads the whole map at `path` with povcodec's validating reader (map_reader.h): the counts
 * against the file size, and with a trailer its magic, version, scheme, table checksum, its
 * own CRC and the body's CRC. Returns 0 and fills *facts when the map is good; otherwise -1,
 * and `message` (when not NULL and message_size > 0) holds one line, NUL-terminated and cut to
 * fit: "PATH: byte OFFSET: what is wrong". */
int povcodec_check_map(const char* path, struct povcodec_map_facts* facts, char* message,
                       size_t message_size);

/* ---------------------------------------------------------------------------------------------
 * Photon files as a renderer saves and loads them (c_api_output.cpp): the same output rules as
 * every file povcodec writes (io/output_file.h) and a map read once, then checked and loaded
 * from that one copy. Each function below returns 0 on success; on failure -1 and, when
 * message is not NULL and message_size > 0, one NUL-terminated line naming the file.
 * --------------------------------------------------------------------------------------------- */

/* An output file being written: a temporary file in the folder of path's final target (a
 * symbolic link is written through; a FIFO or a device is written directly), renamed over it by
 * povcodec_output_commit after fsync. path must not be any of the `input_count` files `inputs`
 * (same device and inode). NULL on failure (nothing is created). Signals are the renderer's:
 * the temporary file (".povcodec-XXXXXX.tmp") is removed on every failure and by
 * povcodec_output_discard, but not when the process is killed; the old file then stays. */
struct povcodec_output;
struct povcodec_output* povcodec_output_create(const char* path, const char* const* inputs,
                                               size_t input_count, char* message,
                                               size_t message_size);

/* Appends size bytes. On failure the temporary file is already removed; call
 * povcodec_output_discard to free out. */
int povcodec_output_write(struct povcodec_output* out, const void* data, size_t size, char* message,
                          size_t message_size);

/* fsync, close and rename over the target, then its folder's fsync; frees out either way. On
 * failure the old file (if any) is untouched and the temporary file is gone. */
int povcodec_output_commit(struct povcodec_output* out, char* message, size_t message_size);

/* Removes the temporary file (a direct output is only closed) and frees out; NULL is allowed. */
void povcodec_output_discard(struct povcodec_output* out);

/* 1 when a and b are one output: the same existing file (device and inode), or, followed
 * through their symbolic links, the same name in the same folder (for files not there yet);
 * else 0. */
int povcodec_same_output(const char* a, const char* b);

/* A map read whole into memory, once: a regular file, a pipe, /dev/fd/N or a FIFO, as stock
 * POV-Ray's fopen(path, "rb") reads it. While it waits for data (a FIFO without a writer, a slow
 * pipe) it calls keep_waiting(context) every 100 ms when keep_waiting is not NULL, and gives up
 * when that returns 0. The copy is then checked as povcodec_check_map checks a file, and as
 * `povcodec info` checks it: every kd-tree info byte an axis of POV-Ray's tree (0, 1, 2; POV-Ray
 * indexes three-element arrays with it) and the tree's structure, every location finite. */
struct povcodec_map_bytes {
  unsigned char* data; /* size bytes, malloc'ed: povcodec_free(data) (c_api_exact.h) */
  size_t size;
  struct povcodec_map_facts facts;
};
/* Returns 0 and fills *map, -1 for a map that cannot be read or fails a check (map->data NULL),
 * -2 when keep_waiting gave up (no message). */
int povcodec_read_map(const char* path, int (*keep_waiting)(void* context), void* context,
                      struct povcodec_map_bytes* map, char* message, size_t message_size);

/* povcodec_read_exact (c_api_exact.h) against a map already read by povcodec_read_map, named
 * map_name in messages: the map is not opened again. */
int povcodec_read_exact_for(const char* exact_path, const struct povcodec_map_bytes* map,
                            const char* map_name, double** xyz, uint64_t* surface_count,
                            uint64_t* media_count, char* message, size_t message_size);

#ifdef __cplusplus
}
#endif

#endif /* POVCODEC_C_API_H */
