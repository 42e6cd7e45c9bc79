<rayman>
  <raytracer>
    <shadow use="1" caching="yes"/>
  </raytracer>
</rayman>
