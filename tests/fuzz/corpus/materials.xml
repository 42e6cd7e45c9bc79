<scene>
  <camera>
    <eye x="0" y="0" z="-10"/> <target x="0" y="0" z="0"/>
  </camera>
  <material name="glass">
    <ambient r="0" g="0" b="0.1"/> <diffuse r="0.1" g="0.2" b="0.3"/>
    <specular r="1" g="1" b="1"/> <shininess value="64"/> <reflection value="0.25"/>
  </material>
  <sphere> <position x="0" y="0" z="0"/> <radius value="1"/> <material name="glass"/> </sphere>
  <sphere> <position x="3" y="0" z="0"/> <radius value="1"/> <material name="gold"/> </sphere>
  <sphere> <position x="6" y="0" z="0"/> <radius value="1"/> <material name="gold"/>
           <shadow cast="0" receive="1"/> </sphere>
  <sphere> <position x="9" y="0" z="0"/> <radius value="2"/> </sphere>
</scene>
