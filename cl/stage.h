/* stage.h - how an entry point that the host runs as a stage (host/render/stage.h) is shaped:
   its last two parameters are the item range of the launch, so a long stage can run in chunks
   (the preview's ~30 ms launches) with the same code:
       CS_KERNEL photon_trace(..., STAGE_RANGE) { STAGE_ITEM(i); ... }
   STAGE_ITEM declares the item index and returns from threads past the range. */
#ifndef CS_STAGE_H
#define CS_STAGE_H

#define STAGE_RANGE uint32_t item_offset, uint32_t item_count
#define STAGE_ITEM(i)                                    \
    if (cs_global_id() >= item_count) return;            \
    uint32_t i = item_offset + cs_global_id()

/* For a stage whose work-group meets at a barrier: every thread stays, `active` says whether it
   has an item. */
#define STAGE_ITEM_ALL(i, active)                        \
    int active = cs_global_id() < item_count;            \
    uint32_t i = item_offset + cs_global_id()

#endif
