<scene version="3.0.0">
<sensor type="perspective"><transform name="to_world"><lookat origin="0,0,5" target="0,0,0"/></transform></sensor>
<shape type="sphere"><bsdf type="roughconductor"><string name="distribution" value="ggx"/><rgb name="eta" value="0.2, 0.3, 0.4"/><rgb name="k" value="3, -1, 2"/></bsdf></shape>
</scene>
