<?xml version="1.0" encoding="utf-8"?>
<!-- Every photon into one hit point: a 1x1 film sees the centre of a lit 2x2 square whose one hit
     point's radius (initial_radius 100) holds the whole square; photons bounce off it into the
     void, so each deposit carries the same flux. tests/test_ppm.cpp (on PoCL) and
     tests/test_cuda.cpp (billions of photons on the GPU) check the statistics' arithmetic on it;
     `caustic render tests/data/one-hit-point.xml --passes P --photons N` times it. -->
<scene version="3.0.0">
    <integrator type="ppm">
        <float name="initial_radius" value="100"/>
        <float name="alpha" value="0.7"/>
        <integer name="max_depth" value="4"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="1"/>
        <transform name="to_world">
            <lookat origin="0, 0, 2" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <film type="hdrfilm">
            <integer name="width" value="1"/>
            <integer name="height" value="1"/>
        </film>
    </sensor>
    <shape type="rectangle">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5, 0.5, 0.5"/>
        </bsdf>
    </shape>
    <emitter type="point">
        <point name="position" x="0" y="0" z="1"/>
        <rgb name="intensity" value="1, 1, 1"/>
    </emitter>
</scene>
