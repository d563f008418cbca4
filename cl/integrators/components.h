/* components.h - the four parts of the rendering equation in Jensen's accurate photon mapping,
   told apart by the first vertex the eye sees (x) and what the light did before:
     COMPONENT_DIRECT    emission seen at x, and direct light at x's diffuse part (E D L)
     COMPONENT_SPECULAR  everything seen through x's specular lobes (E S ...)
     COMPONENT_CAUSTIC   light focused onto x's diffuse part by specular surfaces (E D S+ L)
     COMPONENT_INDIRECT  light reflected diffusely at least once more before x (E D ... D ...)
   Every path belongs to exactly one, so the four images add up to the full one. An integrator
   that can render one of them alone (path, pm_accurate, fg1) is compiled with -DCOMPONENTS=mask;
   the default renders all and compiles none of the bookkeeping. */
#ifndef CS_COMPONENTS_H
#define CS_COMPONENTS_H

#define COMPONENT_DIRECT 1u
#define COMPONENT_SPECULAR 2u
#define COMPONENT_CAUSTIC 4u
#define COMPONENT_INDIRECT 8u
#define COMPONENTS_ALL 15u

#ifndef COMPONENTS
#define COMPONENTS COMPONENTS_ALL
#endif

/* 1 when a contribution of class c is rendered (a constant 1 in the default build, whatever c) */
#if COMPONENTS == COMPONENTS_ALL
#define COMPONENT_ON(c) 1
#else
#define COMPONENT_ON(c) ((COMPONENTS & (c)) != 0u)
#endif

#endif
