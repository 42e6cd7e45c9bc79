<!-- Edge case found in review: see tests/test_optimizations.cpp EdgeScenes -->
<scene>
  <camera>
    <eye x="0" y="5" z="-10"/> <target x="0" y="0" z="0"/> <up x="0" y="1" z="0"/>
    <plane near="1.0" far="100.0"/>
    <fov value="60"/>
  </camera>
  <light>
    <position x="0" y="10" z="0"/>
    <ambient r="0.1" g="0.1" b="0.1"/> <diffuse r="0.6" g="0.6" b="0.6"/> <specular r="0.8" g="0.8" b="0.8"/>
    <attenuation constant="1" linear="0" quadric="0"/>
    <range value="2000"/>
  </light>
  <light>
    <position x="8" y="3" z="0"/>
    <ambient r="0.05" g="0.05" b="0.05"/> <diffuse r="0" g="0" b="0"/> <specular r="0" g="0" b="0"/>
    <attenuation constant="1" linear="0" quadric="0"/>
    <range value="2000"/>
  </light>
  <sphere> <position x="0" y="1" z="0"/> <radius value="1"/> <material name="gold"/> </sphere>
  <plane> <position x="0" y="0" z="0"/> <normal a="0" b="1" c="0"/> <material name="silver"/> </plane>
</scene>
