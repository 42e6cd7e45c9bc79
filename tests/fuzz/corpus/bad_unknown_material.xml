<scene>
  <camera>
    <eye x="0" y="0" z="-10"/> <target x="0" y="0" z="0"/>
  </camera>
  <sphere> <position x="0" y="0" z="0"/> <radius value="1"/> <material name="unobtanium"/> </sphere>
</scene>
