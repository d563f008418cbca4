<?xml version="1.0" encoding="utf-8"?>
<!-- Normal and bump maps as Mitsuba 3.9.1 defines them (docs/accuracy.md compares the two renderers on
     this file): Mitsuba's Cornell box with textures/normal-bumps.png (raw) under a normalmap bsdf
       floor       a diffuse floor, the map 4 x 4 times across its uvs
       sphere      a diffuse sphere, 8 x 4 times over its (phi, theta) uvs
       cube        a rough conductor (GGX, alpha 0.25) on each face's uvs
     and a bumpmap on the back wall: textures/bump-heights.png (raw), scale 0.02, twice across
     with Mitsuba's defaults: flip_invalid_normals and use_shadowing_function on. The map is made
     by scripts/make-assets.py. -->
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
        <bsdf type="normalmap">
            <texture type="bitmap" name="normalmap">
                <string name="filename" value="textures/normal-bumps.png"/>
                <boolean name="raw" value="true"/>
                <transform name="to_uv"><scale x="4" y="4"/></transform>
            </texture>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.75, 0.7"/></bsdf>
        </bsdf>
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
        <bsdf type="bumpmap">
            <texture type="bitmap" name="heights">
                <string name="filename" value="textures/bump-heights.png"/>
                <boolean name="raw" value="true"/>
                <transform name="to_uv"><scale x="2" y="2"/></transform>
            </texture>
            <float name="scale" value="0.02"/>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.885809, 0.698859, 0.666422"/></bsdf>
        </bsdf>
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

    <shape type="sphere" id="sphere">
        <transform name="to_world">
            <rotate x="1" angle="70"/>
            <scale value="0.32"/>
            <translate x="-0.35" y="-0.68" z="0.2"/>
        </transform>
        <bsdf type="normalmap">
            <texture type="bitmap" name="normalmap">
                <string name="filename" value="textures/normal-bumps.png"/>
                <boolean name="raw" value="true"/>
                <transform name="to_uv"><scale x="8" y="4"/></transform>
            </texture>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.6, 0.3"/></bsdf>
        </bsdf>
    </shape>

    <shape type="cube" id="cube">
        <transform name="to_world">
            <scale value="0.28"/>
            <rotate y="1" angle="-25"/>
            <translate x="0.45" y="-0.72" z="0.1"/>
        </transform>
        <bsdf type="normalmap">
            <texture type="bitmap" name="normalmap">
                <string name="filename" value="textures/normal-bumps.png"/>
                <boolean name="raw" value="true"/>
            </texture>
            <bsdf type="roughconductor">
                <string name="distribution" value="ggx"/>
                <float name="alpha" value="0.25"/>
                <rgb name="specular_reflectance" value="0.9, 0.9, 0.95"/>
            </bsdf>
        </bsdf>
    </shape>
</scene>
