<?xml version="1.0" encoding="utf-8"?>
<!-- Masks as Mitsuba 3.9.1 defines them (docs/accuracy.md compares the two renderers on this file,
     Mitsuba's side rendered with its volpath, as its docs advise for masks): Mitsuba's Cornell box
     with three mask bsdfs, each wrapping a two-sided diffuse
       leaf    a square cut into a leaf by textures/leaf-mask.png (sRGB-decoded, as by default),
               tilted under the light: its shadow on the floor has the leaf's holes
       screen  opacity 0.5, a value: half the light passes
       cage    a sphere whose checkerboard opacity (1 or 0) cuts it into a cage
     The mask is made by scripts/make-assets.py. -->
<scene version="3.0.0">
    <default name="integrator" value="path"/>
    <default name="spp" value="64"/>
    <default name="resx" value="512"/>
    <default name="resy" value="512"/>

    <integrator type="$integrator">
        <integer name="max_depth" value="8"/>
    </integrator>

    <sensor type="perspective">
        <string name="fov_axis" value="smaller"/>
        <float name="near_clip" value="0.001"/>
        <float name="far_clip" value="100.0"/>
        <float name="focus_distance" value="1000"/>
        <float name="fov" value="39.3077"/>
        <transform name="to_world">
            <lookat origin="0, 0, 3.9" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$resx"/>
            <integer name="height" value="$resy"/>
            <rfilter type="box"/>
            <string name="pixel_format" value="rgb"/>
            <string name="component_format" value="float32"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.885809, 0.698859, 0.666422"/>
    </bsdf>
    <bsdf type="diffuse" id="green">
        <rgb name="reflectance" value="0.105421, 0.37798, 0.076425"/>
    </bsdf>
    <bsdf type="diffuse" id="red">
        <rgb name="reflectance" value="0.570068, 0.0430135, 0.0443706"/>
    </bsdf>

    <shape type="rectangle" id="light">
        <transform name="to_world">
            <scale x="0.23" y="0.19" z="0.19"/>
            <rotate x="1" angle="90"/>
            <translate x="0" y="0.99" z="0.01"/>
        </transform>
        <ref id="white"/>
        <emitter type="area">
            <rgb name="radiance" value="18.387, 13.9873, 6.75357"/>
        </emitter>
    </shape>

        <shape type="rectangle" id="floor">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <translate x="0" y="-1" z="0"/>
        </transform>
        <ref id="white"/>
    </shape>

    <shape type="rectangle" id="ceiling">
        <transform name="to_world">
            <rotate x="1" angle="90"/>
            <translate x="0" y="1" z="0"/>
        </transform>
        <ref id="white"/>
    </shape>

    <shape type="rectangle" id="back">
        <transform name="to_world">
            <translate x="0" y="0" z="-1"/>
        </transform>
        <ref id="white"/>
    </shape>

    <shape type="rectangle" id="green-wall">
        <transform name="to_world">
            <rotate y="1" angle="-90"/>
            <translate x="1" y="0" z="0"/>
        </transform>
        <ref id="green"/>
    </shape>

    <shape type="rectangle" id="red-wall">
        <transform name="to_world">
            <rotate y="1" angle="90"/>
            <translate x="-1" y="0" z="0"/>
        </transform>
        <ref id="red"/>
    </shape>

    <!-- a leaf cut out of a square by its opacity texture, tilted under the light -->
    <shape type="rectangle" id="leaf">
        <transform name="to_world">
            <scale value="0.5"/>
            <rotate x="1" angle="-50"/>
            <rotate y="1" angle="20"/>
            <translate x="0.05" y="-0.05" z="-0.1"/>
        </transform>
        <bsdf type="mask">
            <texture type="bitmap" name="opacity">
                <string name="filename" value="textures/leaf-mask.png"/>
            </texture>
            <bsdf type="twosided">
                <bsdf type="diffuse"><rgb name="reflectance" value="0.25, 0.55, 0.12"/></bsdf>
            </bsdf>
        </bsdf>
    </shape>

    <!-- a half-opaque screen: opacity 0.5, a value -->
    <shape type="rectangle" id="screen">
        <transform name="to_world">
            <scale x="0.3" y="0.45"/>
            <rotate y="1" angle="35"/>
            <translate x="-0.5" y="-0.55" z="0.15"/>
        </transform>
        <bsdf type="mask">
            <float name="opacity" value="0.5"/>
            <bsdf type="twosided">
                <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.3, 0.75"/></bsdf>
            </bsdf>
        </bsdf>
    </shape>

    <!-- a sphere cut into a cage by a checkerboard's opacity (1 or 0): its inside shows through -->
    <shape type="sphere" id="cage">
        <transform name="to_world">
            <rotate x="1" angle="70"/>
            <scale value="0.3"/>
            <translate x="0.45" y="-0.7" z="0.25"/>
        </transform>
        <bsdf type="mask">
            <texture type="checkerboard" name="opacity">
                <rgb name="color0" value="1, 1, 1"/>
                <rgb name="color1" value="0, 0, 0"/>
                <transform name="to_uv"><scale x="8" y="4"/></transform>
            </texture>
            <bsdf type="twosided">
                <bsdf type="diffuse"><rgb name="reflectance" value="0.75, 0.45, 0.15"/></bsdf>
            </bsdf>
        </bsdf>
    </shape>
</scene>
