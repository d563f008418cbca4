/* scan_chunk.h - the sizes of the device prefix sum, shared with its host driver. */
#ifndef CS_SCAN_CHUNK_H
#define CS_SCAN_CHUNK_H
/* the values one work-group scans (its tile), held in shared memory: 16.5 KiB with padding */
#define SCAN_TILE 4096u
/* the largest work-group the scan's shared arrays hold (CUDA's block limit) */
#define SCAN_GROUP_MAX 1024u
#endif
