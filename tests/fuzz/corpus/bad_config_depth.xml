<rayman>
  <raytracer>
    <shading use="1"/>
    <reflection depth="65"/>
  </raytracer>
</rayman>
