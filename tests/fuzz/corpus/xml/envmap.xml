<?xml version="1.0" encoding="utf-8"?>
<!-- An environment map (Mitsuba 3's envmap, textures/sky.exr from scripts/make-sky-envmap.py): a
     blue sky over a dark ground and a small bright sun (4 degrees across) 35 degrees up. On a grey floor, a glass
     sphere that focuses the sun into a caustic, a gold sphere and a white diffuse sphere, each
     casting a sharp shadow. The map is turned 20 degrees about +Y by its to_world. Mitsuba 3
     renders the same file with -D integrator=path (docs/accuracy.md compares the two). -->
<scene version="3.0.0">
    <default name="integrator" value="path"/>
    <default name="spp" value="64"/>
    <default name="resx" value="512"/>
    <default name="resy" value="384"/>

    <integrator type="$integrator">
        <integer name="max_depth" value="8"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 1.6, 6" target="0, 0.7, 0" up="0, 1, 0"/>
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

    <emitter type="envmap">
        <string name="filename" value="textures/sky.exr"/>
        <float name="scale" value="1"/>
        <transform name="to_world">
            <rotate y="1" angle="20"/>
        </transform>
    </emitter>

    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <scale value="40"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5, 0.5, 0.5"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="glass">
        <point name="center" x="-1.2" y="0.6" z="0.3"/>
        <float name="radius" value="0.6"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="gold">
        <point name="center" x="0.2" y="0.5" z="-0.4"/>
        <float name="radius" value="0.5"/>
        <bsdf type="conductor">
            <string name="material" value="Au"/>
        </bsdf>
    </shape>

    <shape type="sphere" id="white">
        <point name="center" x="1.3" y="0.45" z="0.5"/>
        <float name="radius" value="0.45"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8, 0.8, 0.8"/>
        </bsdf>
    </shape>
</scene>
