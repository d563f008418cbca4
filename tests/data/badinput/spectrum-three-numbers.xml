<scene version="3.0.0">
<sensor type="perspective"><transform name="to_world"><lookat origin="0,0,5" target="0,0,0"/></transform></sensor>
<shape type="sphere"><bsdf type="conductor"><spectrum name="eta" filename="three-numbers.spd"/><rgb name="k" value="3, 2, 1"/></bsdf></shape>
</scene>
