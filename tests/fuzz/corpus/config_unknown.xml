<config>
  <system>
    <resolution width="64" height="48" depth="8"/>
  </system>
  <raytracer>
    <frobnicate/>
    <shadow use="0"/>
  </raytracer>
  <display/>
</config>
