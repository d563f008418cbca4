<scene version="3.0.0">
<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="2147483647"/><integer name="height" value="1"/></film></sensor>
<shape type="sphere"/>
</scene>
