<?xml version="1.0" encoding="utf-8"?>
<!-- Area lights whose radiance is a texture, as Mitsuba 3.9.1 reads them (docs/accuracy.md
     compares the two renderers on this file): Mitsuba's Cornell box lit by three of them
       ceiling  a rectangle whose radiance is textures/glow-f.exr (linear floats, bilinear): a
                bright F and a blue bar on a dim ground; its light on the floor is the F, blurred
       ball     a sphere whose radiance is a checkerboard (its uv: angles about its axis; Mitsuba
                reads a checkerboard's colours as reflectances, in [0, 1], a radiance's too)
       badge    a disk on the back wall whose radiance is textures/letter-f.png (sRGB-decoded)
     and a white sphere that casts their shadows. caustic draws the lights' points following their
     textures; so does Mitsuba, through each shape's uv, which covers the unit square once on all
     three shapes here. The textures are made by scripts/make-assets.py. -->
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

    <shape type="rectangle" id="ceiling-light">
        <transform name="to_world">
            <scale x="0.6" y="0.45"/>
            <rotate x="1" angle="90"/>
            <translate x="0" y="0.99" z="0"/>
        </transform>
        <ref id="white"/>
        <emitter type="area">
            <texture type="bitmap" name="radiance">
                <string name="filename" value="textures/glow-f.exr"/>
            </texture>
        </emitter>
    </shape>

    <shape type="sphere" id="ball">
        <transform name="to_world">
            <rotate x="1" angle="60"/>
            <scale value="0.16"/>
            <translate x="-0.5" y="-0.35" z="0.2"/>
        </transform>
        <ref id="white"/>
        <emitter type="area">
            <texture type="checkerboard" name="radiance">
                <rgb name="color0" value="1.0, 0.45, 0.1"/>
                <rgb name="color1" value="0.02, 0.02, 0.04"/>
                <transform name="to_uv"><scale x="6" y="3"/></transform>
            </texture>
        </emitter>
    </shape>

    <shape type="disk" id="badge">
        <transform name="to_world">
            <scale value="0.25"/>
            <translate x="0.4" y="0.3" z="-0.99"/>
        </transform>
        <ref id="white"/>
        <emitter type="area">
            <texture type="bitmap" name="radiance">
                <string name="filename" value="textures/letter-f.png"/>
            </texture>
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

    <shape type="sphere" id="white-ball">
        <transform name="to_world">
            <scale value="0.3"/>
            <translate x="0.3" y="-0.7" z="0.15"/>
        </transform>
        <ref id="white"/>
    </shape>
</scene>
