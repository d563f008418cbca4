<scene version="3.0.0">
<sensor type="perspective"><transform name="to_world"><lookat origin="0,0,5" target="0,0,0"/></transform></sensor>
<shape type="sphere"><bsdf type="principled"><float name="eta" value="1.5"/><float name="specular" value="0.5"/></bsdf></shape>
</scene>
