<scene>
  <camera>
    <eye x="0" y="0" z="-10"/> <target x="0" y="0" z="0"/>
  </camera>
  <sphere> <position x="0" y="0" z="0"/> <radius value="1"/> </sphere>
  <group bound="aabb">
    <sphere> <position x="1" y="0" z="0"/> <radius value="1"/> </sphere>
    <group>
      <sphere> <position x="2" y="0" z="0"/> <radius value="1"/> </sphere>
      <sphere> <position x="3" y="0" z="0"/> <radius value="1"/> </sphere>
    </group>
    <group bound="sphere">
      <sphere> <position x="4" y="0" z="0"/> <radius value="1"/> </sphere>
    </group>
  </group>
  <group bound="sphere">
    <sphere> <position x="5" y="0" z="0"/> <radius value="1"/> </sphere>
  </group>
</scene>
