<scene version="3.0.0">
<sensor type="perspective"><transform name="to_world"><lookat origin="0,0,5" target="0,0,0"/></transform></sensor>
<shape type="sphere"/>
<emitter type="envmap"><string name="filename" value="../envmaps/nan-texel.exr"/></emitter>
</scene>
