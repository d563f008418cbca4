<?xml version="1.0" encoding="utf-8"?>
<!-- Mesh files as Mitsuba 3 reads them (docs/accuracy.md compares the two renderers on this file):
     Mitsuba's Cornell box (cornell-box.xml) with three Stanford bunnies made by
     scripts/make-assets.py from meshes/bunny-closed.obj:
       left    meshes/bunny.ply, binary PLY without normals: smoothed by the renderer (Mitsuba's
               angle-weighted vertex normals)
       middle  meshes/bunny.serialized, mesh 0: float32 with the normals stored in the file,
               turned 40 degrees
       right   meshes/bunny.serialized, mesh 1: float64, face_normals: flat facets
     Mitsuba 3 renders it too: -D integrator=path. -->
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

    <bsdf type="diffuse" id="blue">
        <rgb name="reflectance" value="0.2, 0.3, 0.7"/>
    </bsdf>

    <!-- the bunny: 0.154 units tall in the file, its base at y = 0.0334; scaled by 4 -->
    <shape type="ply" id="bunny-ply">
        <string name="filename" value="meshes/bunny.ply"/>
        <transform name="to_world">
            <scale value="4"/>
            <translate x="-0.5" y="-1.1334" z="0.1"/>
        </transform>
        <ref id="white"/>
    </shape>

    <shape type="serialized" id="bunny-serialized-normals">
        <string name="filename" value="meshes/bunny.serialized"/>
        <integer name="shape_index" value="0"/>
        <transform name="to_world">
            <scale value="4"/>
            <rotate y="1" angle="40"/>
            <translate x="0.1" y="-1.1334" z="-0.3"/>
        </transform>
        <ref id="blue"/>
    </shape>

    <shape type="serialized" id="bunny-serialized-flat">
        <string name="filename" value="meshes/bunny.serialized"/>
        <integer name="shape_index" value="1"/>
        <boolean name="face_normals" value="true"/>
        <transform name="to_world">
            <scale value="4"/>
            <rotate y="1" angle="-30"/>
            <translate x="0.6" y="-1.1334" z="0.2"/>
        </transform>
        <ref id="white"/>
    </shape>
</scene>
