<config>
  <raytracer>
    <threads value="-1"/>
  </raytracer>
</config>
