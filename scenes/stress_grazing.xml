<!-- Stress scene (issue 5): grazing light, 0.05 above a floor plane 1000 units away, so every
     shadow ray leaves the floor at about 0.003 degrees. -->
<scene>
  <camera>
    <eye x="0" y="5" z="-12"/> <target x="0" y="0" z="0"/> <up x="0" y="1" z="0"/>
    <fov value="60"/>
  </camera>
  <background r="0.05" g="0.05" b="0.1"/>
  <material name="mirror"> <ambient r="0.05" g="0.05" b="0.05"/> <diffuse r="0.3" g="0.3" b="0.35"/> <specular r="0.9" g="0.9" b="0.9"/> <shininess value="64"/> <reflection value="0.6"/> </material>
  <material name="matte"> <ambient r="0.1" g="0.1" b="0.1"/> <diffuse r="0.7" g="0.6" b="0.5"/> <specular r="0.2" g="0.2" b="0.2"/> <shininess value="8"/> <reflection value="0.2"/> </material>
  <light> <position x="1000" y="0.05" z="0"/> <ambient r="0.05" g="0.05" b="0.05"/> <diffuse r="0.9" g="0.9" b="0.9"/> <specular r="0.7" g="0.7" b="0.7"/> </light>
  <light> <position x="0" y="2.05" z="1000"/> <ambient r="0.05" g="0.05" b="0.05"/> <diffuse r="0.9" g="0.9" b="0.9"/> <specular r="0.7" g="0.7" b="0.7"/> </light>
  <plane> <position x="0" y="0" z="0"/> <normal a="0" b="1" c="0"/> <material name="matte"/> </plane>
  <sphere> <position x="0" y="1" z="0"/> <radius value="1"/> <material name="mirror"/> </sphere>
  <sphere> <position x="-3" y="0.5" z="1"/> <radius value="0.5"/> <material name="matte"/> </sphere>
</scene>
