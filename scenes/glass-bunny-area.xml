<?xml version="1.0" encoding="utf-8"?>
<!-- glass-bunny.xml under a small area light (0.3 x 0.3, where the spot light stands, facing the
     bunny, about the spot's intensity along its axis) instead of the spot light: the same caustic,
     but one that a path tracer can converge (it reaches the light through the glass by BSDF
     sampling), so path-traced references of it show the caustic. The reference scene for
     caustics; mesh credits in meshes/CREDITS.md. -->
<scene version="3.0.0">
    <default name="integrator" value="whitted"/>
    <default name="spp" value="16"/>
    <default name="resx" value="640"/>
    <default name="resy" value="480"/>

    <integrator type="$integrator">
        <integer name="max_depth" value="12"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="38"/>
        <transform name="to_world">
            <lookat origin="0, 1.2, 3.4" target="0, 0.42, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$resx"/>
            <integer name="height" value="$resy"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="floor">
        <rgb name="reflectance" value="0.75, 0.72, 0.68"/>
    </bsdf>
    <bsdf type="diffuse" id="wall">
        <rgb name="reflectance" value="0.45, 0.5, 0.6"/>
    </bsdf>

    <!-- the bunny: 0.154 units tall in the file, scaled to about 0.92 and set on the floor -->
    <shape type="obj">
        <string name="filename" value="meshes/bunny-closed.obj"/>
        <boolean name="face_normals" value="true"/>
        <transform name="to_world">
            <scale value="6"/>
            <translate x="0.1" y="-0.2" z="0"/>
        </transform>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1.0"/>
        </bsdf>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="3"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="floor"/>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="3"/>
            <translate z="-1.5"/>
        </transform>
        <ref id="wall"/>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.15"/>
            <lookat origin="1.2, 2.8, 1.0" target="0, 0.3, 0" up="0, 1, 0"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0, 0, 0"/>
        </bsdf>
        <emitter type="area">
            <rgb name="radiance" value="155, 144, 122"/>
        </emitter>
    </shape>

    <emitter type="constant">
        <rgb name="radiance" value="0.08, 0.09, 0.11"/>
    </emitter>
</scene>
