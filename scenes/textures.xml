<?xml version="1.0" encoding="utf-8"?>
<!-- Textures as Mitsuba 3 defines them (docs/accuracy.md compares the two renderers on this file):
     Mitsuba's Cornell box (cornell-box.xml) with
       back wall   textures/letter-f.png (8-bit sRGB, bilinear, repeat) on a rectangle's uvs
       floor       a checkerboard, 4 x 4 periods through to_uv
       bunny       meshes/bunny.ply's own uvs, letter-f.png nearest, mirrored, twice across
       cube        textures/letter-f.exr (float, linear), clamped, on the cube's per-face uvs
       sphere      a checkerboard on the sphere's (phi, theta) uvs, turned by to_world
       sign        meshes/sign.obj on the red wall: an OBJ's vt, flipped by Mitsuba's default
     The assets are made by scripts/make-assets.py. Mitsuba 3 renders it too. -->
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

    <texture type="bitmap" id="letter-f">
        <string name="filename" value="textures/letter-f.png"/>
    </texture>

    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <translate x="0" y="-1" z="0"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="checkerboard" name="reflectance">
                <rgb name="color0" value="0.8, 0.8, 0.75"/>
                <rgb name="color1" value="0.15, 0.2, 0.3"/>
                <transform name="to_uv">
                    <scale x="4" y="4"/>
                </transform>
            </texture>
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
        <bsdf type="diffuse">
            <ref name="reflectance" id="letter-f"/>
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

    <shape type="ply" id="bunny">
        <string name="filename" value="meshes/bunny.ply"/>
        <transform name="to_world">
            <scale value="4"/>
            <translate x="-0.45" y="-1.1334" z="0.2"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="textures/letter-f.png"/>
                <string name="filter_type" value="nearest"/>
                <string name="wrap_mode" value="mirror"/>
                <transform name="to_uv">
                    <scale x="2" y="2"/>
                </transform>
            </texture>
        </bsdf>
    </shape>

    <shape type="cube" id="cube">
        <transform name="to_world">
            <scale value="0.28"/>
            <rotate y="1" angle="-25"/>
            <translate x="0.45" y="-0.72" z="0.1"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="textures/letter-f.exr"/>
                <string name="wrap_mode" value="clamp"/>
            </texture>
        </bsdf>
    </shape>

    <shape type="obj" id="sign">
        <string name="filename" value="meshes/sign.obj"/>
        <transform name="to_world">
            <scale x="0.3" y="0.225"/>
            <rotate y="1" angle="90"/>
            <translate x="-0.99" y="0.3" z="0"/>
        </transform>
        <bsdf type="diffuse">
            <ref name="reflectance" id="letter-f"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="sphere">
        <transform name="to_world">
            <rotate x="1" angle="70"/>
            <scale value="0.25"/>
            <translate x="0.05" y="0.2" z="-0.4"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="checkerboard" name="reflectance">
                <rgb name="color0" value="0.75, 0.45, 0.1"/>
                <rgb name="color1" value="0.1, 0.3, 0.2"/>
                <transform name="to_uv">
                    <scale x="8" y="4"/>
                </transform>
            </texture>
        </bsdf>
    </shape>
</scene>
