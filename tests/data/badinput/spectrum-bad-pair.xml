<scene version="3.0.0">
<sensor type="perspective"><transform name="to_world"><lookat origin="0,0,5" target="0,0,0"/></transform></sensor>
<shape type="sphere"><bsdf type="diffuse"><spectrum name="reflectance" value="400:0.5, 500:"/></bsdf></shape>
</scene>
