<?xml version="1.0" encoding="utf-8"?>
<!-- Mitsuba 3's principled BSDF (what Blender's exporter writes) in the Cornell box of
     cornell-box.xml: an orange sphere with every parameter away from its default (metallic 0.3,
     spec_trans 0.4 so that it is partly glass, anisotropic, sheen, clearcoat, eta 1.45); a small
     box of brushed gold-coloured metal (metallic 1, anisotropic 0.6); a tall box whose base colour
     is a checkerboard and whose roughness is a texture (the letter F: smooth inside it), under a
     glossy clearcoat with sheen; a floor of the defaults with specular 0.8 and flatness 0.5.
     Mitsuba 3 renders the same file with -D integrator=path (docs/accuracy.md compares the two). -->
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
        <bsdf type="principled">
            <rgb name="base_color" value="0.6, 0.6, 0.6"/>
            <float name="specular" value="0.8"/>
            <float name="flatness" value="0.5"/>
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

    <shape type="sphere" id="sphere">
        <point name="center" x="0.45" y="-0.72" z="0.4"/>
        <float name="radius" value="0.28"/>
        <bsdf type="principled">
            <rgb name="base_color" value="0.8, 0.3, 0.2"/>
            <float name="roughness" value="0.4"/>
            <float name="metallic" value="0.3"/>
            <float name="spec_tint" value="0.4"/>
            <float name="anisotropic" value="0.5"/>
            <float name="sheen" value="0.7"/>
            <float name="sheen_tint" value="0.3"/>
            <float name="clearcoat" value="0.6"/>
            <float name="clearcoat_gloss" value="0.7"/>
            <float name="spec_trans" value="0.4"/>
            <float name="eta" value="1.45"/>
        </bsdf>
    </shape>

    <shape type="cube" id="small-box">
        <transform name="to_world">
            <scale value="0.25"/>
            <rotate y="1" angle="-17"/>
            <translate x="0.35" y="-0.75" z="-0.35"/>
        </transform>
        <bsdf type="principled">
            <rgb name="base_color" value="0.9, 0.6, 0.3"/>
            <float name="metallic" value="1"/>
            <float name="roughness" value="0.3"/>
            <float name="anisotropic" value="0.6"/>
        </bsdf>
    </shape>

    <shape type="cube" id="large-box">
        <transform name="to_world">
            <scale x="0.3" y="0.61" z="0.3"/>
            <rotate y="1" angle="18.25"/>
            <translate x="-0.33" y="-0.4" z="-0.28"/>
        </transform>
        <bsdf type="principled">
            <texture type="checkerboard" name="base_color">
                <rgb name="color0" value="0.1, 0.2, 0.7"/>
                <rgb name="color1" value="0.8, 0.8, 0.8"/>
                <transform name="to_uv"><scale value="4"/></transform>
            </texture>
            <texture type="bitmap" name="roughness">
                <string name="filename" value="textures/letter-f.png"/>
            </texture>
            <float name="clearcoat" value="1"/>
            <float name="clearcoat_gloss" value="0.9"/>
            <float name="sheen" value="1"/>
            <float name="sheen_tint" value="0.5"/>
        </bsdf>
    </shape>
</scene>
