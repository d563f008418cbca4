/* film.h - the film on the device: per pixel the sum of radiance in double and the number of
   samples kept (non-finite samples are discarded and left out of the mean). Integrators that
   estimate per pixel write a launch's float sums (r, g, b, discarded) and film_accumulate folds
   them in, so the image stays on the device until one is wanted. Adding float sums into double
   in launch order is exactly what the host fold did, so the image is the same bit for bit. */
#ifndef CS_FILM_H
#define CS_FILM_H

#if CS_HAS_FP64
CS_KERNEL film_accumulate(CS_GLOBAL double *film, CS_GLOBAL uint32_t *kept, CS_GLOBAL const float4 *sums,
                          uint32_t samples, STAGE_RANGE) {
    STAGE_ITEM(i);
    float4 s = sums[i];
    film[3u * i] += (double)s.x;
    film[3u * i + 1u] += (double)s.y;
    film[3u * i + 2u] += (double)s.z;
    kept[i] += samples - (uint32_t)s.w;
}
#endif

#endif
