<!-- Stress scene (issue 5): a sphere of radius 1e6 used as the floor (its centre 1e6 below the
     origin, so float knows its surface only to ~0.03), with small reflective spheres on it. -->
<scene>
  <camera>
    <eye x="0" y="3" z="-10"/> <target x="0" y="0.5" z="0"/> <up x="0" y="1" z="0"/>
    <fov value="60"/>
  </camera>
  <background r="0.2" g="0.3" b="0.5"/>
  <material name="mirror"> <ambient r="0.05" g="0.05" b="0.05"/> <diffuse r="0.3" g="0.3" b="0.35"/> <specular r="0.9" g="0.9" b="0.9"/> <shininess value="64"/> <reflection value="0.6"/> </material>
  <material name="matte"> <ambient r="0.1" g="0.1" b="0.1"/> <diffuse r="0.7" g="0.6" b="0.5"/> <specular r="0.2" g="0.2" b="0.2"/> <shininess value="8"/> <reflection value="0.2"/> </material>
  <light> <position x="5" y="20" z="-5"/> <ambient r="0.05" g="0.05" b="0.05"/> <diffuse r="0.9" g="0.9" b="0.9"/> <specular r="0.7" g="0.7" b="0.7"/> </light>
  <sphere> <position x="0" y="-1000000" z="0"/> <radius value="1000000"/> <material name="matte"/> </sphere>
  <sphere> <position x="0" y="1" z="0"/> <radius value="1"/> <material name="mirror"/> </sphere>
  <sphere> <position x="3" y="0.5" z="2"/> <radius value="0.5"/> <material name="mirror"/> </sphere>
  <sphere> <position x="-3" y="2" z="3"/> <radius value="2"/> <material name="matte"/> </sphere>
</scene>
