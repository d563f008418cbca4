<?xml version="1.0" encoding="utf-8"?>
<!-- Textured parameters of the specular and rough materials, as Mitsuba 3 defines them
     (docs/accuracy.md compares the two renderers on this file): Mitsuba's Cornell box with
       mirror      on the back wall, a conductor whose specular_reflectance is textures/letter-f.png
       sphere      a rough conductor whose alpha is a checkerboard (0.03 / 0.5) on its uvs
       cube        a rough dielectric (alpha 0.2) whose specular_transmittance is letter-f.exr
       panel       a thin dielectric whose specular_reflectance is a checkerboard, before the red wall
     The assets are made by scripts/make-assets.py. -->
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

    <shape type="rectangle" id="mirror">
        <transform name="to_world">
            <scale x="0.4" y="0.3"/>
            <rotate x="1" angle="-30"/>
            <translate x="0.35" y="0.3" z="-0.85"/>
        </transform>
        <bsdf type="conductor">
            <texture type="bitmap" name="specular_reflectance">
                <string name="filename" value="textures/letter-f.png"/>
            </texture>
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
        <bsdf type="roughconductor">
            <string name="distribution" value="ggx"/>
            <texture type="checkerboard" name="alpha">
                <rgb name="color0" value="0.03"/>
                <rgb name="color1" value="0.5"/>
                <transform name="to_uv">
                    <scale x="8" y="4"/>
                </transform>
            </texture>
            <rgb name="specular_reflectance" value="0.9, 0.75, 0.5"/>
        </bsdf>
    </shape>

    <shape type="cube" id="cube">
        <transform name="to_world">
            <scale value="0.28"/>
            <rotate y="1" angle="-25"/>
            <translate x="0.45" y="-0.72" z="0.1"/>
        </transform>
        <bsdf type="roughdielectric">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.2"/>
            <texture type="bitmap" name="specular_transmittance">
                <string name="filename" value="textures/letter-f.exr"/>
                <string name="wrap_mode" value="clamp"/>
            </texture>
        </bsdf>
    </shape>

    <shape type="rectangle" id="panel">
        <transform name="to_world">
            <scale x="0.3" y="0.4"/>
            <rotate y="1" angle="60"/>
            <translate x="-0.6" y="0.3" z="-0.3"/>
        </transform>
        <bsdf type="thindielectric">
            <texture type="checkerboard" name="specular_reflectance">
                <rgb name="color0" value="1, 0.8, 0.3"/>
                <rgb name="color1" value="0.1, 0.2, 0.9"/>
                <transform name="to_uv">
                    <scale x="3" y="4"/>
                </transform>
            </texture>
        </bsdf>
    </shape>
</scene>
