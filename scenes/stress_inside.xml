<!-- Stress scene (issue 5): the camera and the light inside a reflective sphere of radius 50;
     rays start inside and hit its far wall. -->
<scene>
  <camera>
    <eye x="0" y="0" z="-20"/> <target x="0" y="0" z="0"/> <up x="0" y="1" z="0"/>
    <fov value="90"/>
  </camera>
  <background r="1" g="0" b="1"/>
  <material name="mirror"> <ambient r="0.05" g="0.05" b="0.05"/> <diffuse r="0.3" g="0.3" b="0.35"/> <specular r="0.9" g="0.9" b="0.9"/> <shininess value="64"/> <reflection value="0.6"/> </material>
  <material name="matte"> <ambient r="0.1" g="0.1" b="0.1"/> <diffuse r="0.7" g="0.6" b="0.5"/> <specular r="0.2" g="0.2" b="0.2"/> <shininess value="8"/> <reflection value="0.2"/> </material>
  <light> <position x="0" y="30" z="-10"/> <ambient r="0.05" g="0.05" b="0.05"/> <diffuse r="0.9" g="0.9" b="0.9"/> <specular r="0.7" g="0.7" b="0.7"/> </light>
  <sphere> <position x="0" y="0" z="0"/> <radius value="50"/> <material name="matte"/> </sphere>
  <sphere> <position x="0" y="-10" z="10"/> <radius value="5"/> <material name="mirror"/> </sphere>
  <sphere> <position x="12" y="0" z="15"/> <radius value="4"/> <material name="matte"/> </sphere>
</scene>
