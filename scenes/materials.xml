<?xml version="1.0" encoding="utf-8"?>
<!-- Every material caustic reads, one sphere each, in the Cornell box of cornell-box.xml: in
     the back row diffuse, a gold mirror (conductor Au), rough copper (roughconductor, GGX
     alpha 0.2), glass (dielectric), rough glass (roughdielectric, GGX alpha 0.15); in the front
     row a thin glass slab's sphere (thindielectric), plastic, roughplastic, principled (metallic
     0.5, clearcoat) and the mixture material of the classic photon-mapping papers. The
     benchmark of what materials cost renders it against its copy with every BSDF diffuse
     (scripts/diffuse-only.py; docs/benchmarks.md). -->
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

    <shape type="sphere">
        <point name="center" x="-0.72" y="-0.83" z="-0.30"/>
        <float name="radius" value="0.17"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.7, 0.2"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-0.36" y="-0.83" z="-0.30"/>
        <float name="radius" value="0.17"/>
        <bsdf type="conductor"><string name="material" value="Au"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.00" y="-0.83" z="-0.30"/>
        <float name="radius" value="0.17"/>
        <bsdf type="roughconductor"><string name="material" value="Cu"/><string name="distribution" value="ggx"/><float name="alpha" value="0.2"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.36" y="-0.83" z="-0.30"/>
        <float name="radius" value="0.17"/>
        <bsdf type="dielectric"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.72" y="-0.83" z="-0.30"/>
        <float name="radius" value="0.17"/>
        <bsdf type="roughdielectric"><string name="distribution" value="ggx"/><float name="alpha" value="0.15"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-0.72" y="-0.83" z="0.25"/>
        <float name="radius" value="0.17"/>
        <bsdf type="thindielectric"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="-0.36" y="-0.83" z="0.25"/>
        <float name="radius" value="0.17"/>
        <bsdf type="plastic"><rgb name="diffuse_reflectance" value="0.1, 0.3, 0.7"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.00" y="-0.83" z="0.25"/>
        <float name="radius" value="0.17"/>
        <bsdf type="roughplastic"><rgb name="diffuse_reflectance" value="0.7, 0.1, 0.1"/><float name="alpha" value="0.2"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.36" y="-0.83" z="0.25"/>
        <float name="radius" value="0.17"/>
        <bsdf type="principled"><rgb name="base_color" value="0.8, 0.5, 0.2"/><float name="metallic" value="0.5"/><float name="roughness" value="0.3"/><float name="clearcoat" value="0.8"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.72" y="-0.83" z="0.25"/>
        <float name="radius" value="0.17"/>
        <bsdf type="mixture"><rgb name="diffuse" value="0.3, 0.5, 0.3"/><rgb name="reflect" value="0.3"/></bsdf>
    </shape>
</scene>
