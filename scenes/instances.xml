<?xml version="1.0" encoding="utf-8"?>
<!-- Instancing as Mitsuba 3.9.1 defines it (docs/accuracy.md compares the two renderers on this
     file): Mitsuba's Cornell box with a shapegroup (a PLY bunny on a plinth beside a glass ball)
     shown by four instances: moved, turned and scaled, mirrored, and hung upside down from the
     ceiling. The group's triangles are stored once. -->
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

    <!-- a shapegroup: a bunny (PLY, smoothed normals) on a plinth with a glass ball -->
    <shape type="shapegroup" id="bunny-on-plinth">
        <shape type="ply">
            <string name="filename" value="meshes/bunny.ply"/>
            <transform name="to_world">
                <scale value="2.2"/>
                <translate x="0" y="0.13" z="0"/>
            </transform>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.55, 0.3"/></bsdf>
        </shape>
        <shape type="cube">
            <transform name="to_world">
                <scale x="0.2" y="0.07" z="0.2"/>
                <translate x="0" y="0.07" z="0"/>
            </transform>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.3, 0.4, 0.6"/></bsdf>
        </shape>
        <shape type="sphere">
            <point name="center" x="0.13" y="0.19" z="0.1"/>
            <float name="radius" value="0.05"/>
            <bsdf type="dielectric"/>
        </shape>
    </shape>

    <!-- four instances: turned, scaled, mirrored (negative determinant) and lifted -->
    <shape type="instance">
        <ref id="bunny-on-plinth"/>
        <transform name="to_world"><translate x="-0.5" y="-1" z="0.3"/></transform>
    </shape>
    <shape type="instance">
        <ref id="bunny-on-plinth"/>
        <transform name="to_world"><rotate y="1" angle="60"/><scale value="1.4"/><translate x="0.45" y="-1" z="0.2"/></transform>
    </shape>
    <shape type="instance">
        <ref id="bunny-on-plinth"/>
        <transform name="to_world"><scale x="-1" y="1" z="1"/><rotate y="1" angle="-30"/><translate x="-0.1" y="-1" z="-0.5"/></transform>
    </shape>
    <shape type="instance">
        <ref id="bunny-on-plinth"/>
        <transform name="to_world"><rotate z="1" angle="180"/><scale value="0.8"/><translate x="0.3" y="0.95" z="-0.4"/></transform>
    </shape>
</scene>
