<scene version="3.0.0">
<sensor type="perspective"><transform name="to_world"><lookat origin="0,0,5" target="0,0,0"/></transform></sensor>
<shape type="sphere"><bsdf type="principled"><float name="metallic" value="1.5"/></bsdf></shape>
</scene>
