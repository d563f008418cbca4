/* scan_chunk.h - the chunk length of the device prefix sum, shared with its host driver. */
#ifndef CS_SCAN_CHUNK_H
#define CS_SCAN_CHUNK_H
#define SCAN_CHUNK 32u
#endif
