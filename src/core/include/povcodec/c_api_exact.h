/* povcodec's C interface for measurement with exact directions (the patched POV-Ray's
 * `load_exact`, tools/povray/0005): beside c_api.h, in its own header so that a renderer that
 * includes c_api.h everywhere recompiles nothing when this changes. Same conventions as c_api.h
 * (plain C, thread-safe, no exception crosses it); implemented in c_api.cpp. */
#ifndef POVCODEC_C_API_EXACT_H
#define POVCODEC_C_API_EXACT_H

#include <stddef.h>
#include <stdint.h>

#include "povcodec/c_api.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Not a direction scheme (never in a trailer or a saved map): a record's direction bytes hold
 * the index of its exact direction, 24 bits little-endian in bytes[0..2], into the table given
 * to povcodec_use_exact_directions. povcodec_put_direction / get_direction write and read the
 * index, povcodec_decode_direction returns the table's direction (+X and -1 for an index
 * outside it); povcodec_encode and povcodec_encode_direction refuse it as an unknown scheme. */
#define POVCODEC_EXACT_INDEX 0x100
#define POVCODEC_EXACT_INDEX_LIMIT (1u << 24)

/* Reads the exact-direction file at exact_path (format/exact_file.h: each photon's direction
 * before encoding, as save_exact writes it) and checks with povcodec's map reader that it belongs
 * to the map at map_path (the counts and the CRC-32 of the records' locations). Returns 0 and
 * sets *xyz to a malloc'd array of 3 x (surface + media) doubles, x, y, z per photon, surface
 * then media in the map's record order (free it with povcodec_free), and the counts; otherwise
 * -1, *xyz = NULL, and `message` holds one line as for povcodec_check_map. */
int povcodec_read_exact(const char* exact_path, const char* map_path, double** xyz,
                        uint64_t* surface_count, uint64_t* media_count, char* message,
                        size_t message_size);

/* Frees what povcodec_read_exact allocated (NULL is allowed). */
void povcodec_free(void* p);

/* The table POVCODEC_EXACT_INDEX decodes from: count directions, x, y, z each (NULL and 0 for
 * none). Not copied: keep it alive while anything decodes. Call it before the decoding threads
 * start (it is published with release order, read with acquire). Returns 0, or -1 when count
 * exceeds POVCODEC_EXACT_INDEX_LIMIT (the table is then not changed). */
int povcodec_use_exact_directions(const double* xyz, uint64_t count);

#ifdef __cplusplus
}
#endif

#endif /* POVCODEC_C_API_EXACT_H */
