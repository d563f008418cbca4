<?xml version="1.0" encoding="utf-8"?>
<!-- Anisotropic and Beckmann microfacets in the Cornell box of cornell-box.xml: a brushed
     aluminium sphere (roughconductor, Beckmann, alpha_u 0.05 along the sphere's dp/du, the circles
     of latitude, alpha_v 0.35), a gold box whose file names no distribution (Mitsuba's default,
     Beckmann, alpha 0.15), a tall box of rough glass (roughdielectric, GGX, alpha_u 0.3, alpha_v
     a checkerboard of 0.05 and 0.4) and a disk of brushed copper on the back wall (GGX, its dp/du
     radial). Mitsuba 3 renders the same file with -D integrator=path (docs/accuracy.md compares
     the two). -->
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

    <shape type="sphere" id="brushed-sphere">
        <point name="center" x="0.5" y="-0.67" z="0.3"/>
        <float name="radius" value="0.33"/>
        <bsdf type="roughconductor">
            <string name="distribution" value="beckmann"/>
            <float name="alpha_u" value="0.05"/>
            <float name="alpha_v" value="0.35"/>
            <string name="material" value="Al"/>
        </bsdf>
    </shape>

    <shape type="cube" id="small-box">
        <transform name="to_world">
            <scale value="0.22"/>
            <rotate y="1" angle="-17"/>
            <translate x="0.12" y="-0.77" z="-0.62"/>
        </transform>
        <bsdf type="roughconductor">
            <float name="alpha" value="0.15"/>
            <string name="material" value="Au"/>
        </bsdf>
    </shape>

    <shape type="cube" id="large-box">
        <transform name="to_world">
            <scale x="0.3" y="0.55" z="0.3"/>
            <rotate y="1" angle="18.25"/>
            <translate x="-0.38" y="-0.44" z="-0.2"/>
        </transform>
        <bsdf type="roughdielectric">
            <string name="distribution" value="ggx"/>
            <float name="alpha_u" value="0.3"/>
            <texture type="checkerboard" name="alpha_v">
                <float name="color0" value="0.05"/>
                <float name="color1" value="0.4"/>
                <transform name="to_uv">
                    <scale x="3" y="3"/>
                </transform>
            </texture>
            <float name="int_ior" value="1.5"/>
        </bsdf>
    </shape>

    <shape type="disk" id="brushed-disk">
        <transform name="to_world">
            <scale value="0.4"/>
            <translate x="0.3" y="0.35" z="-0.99"/>
        </transform>
        <bsdf type="roughconductor">
            <string name="distribution" value="ggx"/>
            <float name="alpha_u" value="0.4"/>
            <float name="alpha_v" value="0.04"/>
            <string name="material" value="Cu"/>
        </bsdf>
    </shape>
</scene>
