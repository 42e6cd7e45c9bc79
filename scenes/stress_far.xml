<!-- Stress scene (issue 5): a small sphere 1e5 units from the origin (float spacing there is
     1/128), a neighbour shadowing it and a floor plane through a point just as far away. -->
<scene>
  <camera>
    <eye x="100000" y="2" z="99994"/> <target x="100000" y="0" z="100000"/> <up x="0" y="1" z="0"/>
    <fov value="50"/>
  </camera>
  <background r="0.05" g="0.05" b="0.1"/>
  <material name="mirror"> <ambient r="0.05" g="0.05" b="0.05"/> <diffuse r="0.3" g="0.3" b="0.35"/> <specular r="0.9" g="0.9" b="0.9"/> <shininess value="64"/> <reflection value="0.6"/> </material>
  <material name="matte"> <ambient r="0.1" g="0.1" b="0.1"/> <diffuse r="0.7" g="0.6" b="0.5"/> <specular r="0.2" g="0.2" b="0.2"/> <shininess value="8"/> <reflection value="0.2"/> </material>
  <light> <position x="100003" y="10" z="99995"/> <ambient r="0.05" g="0.05" b="0.05"/> <diffuse r="0.9" g="0.9" b="0.9"/> <specular r="0.7" g="0.7" b="0.7"/> </light>
  <sphere> <position x="100000" y="0" z="100000"/> <radius value="1"/> <material name="mirror"/> </sphere>
  <sphere> <position x="100001.5" y="0.5" z="99998.5"/> <radius value="0.5"/> <material name="matte"/> </sphere>
  <plane> <position x="100000" y="-1" z="100000"/> <normal a="0" b="1" c="0"/> <material name="matte"/> </plane>
</scene>
