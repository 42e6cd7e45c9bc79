<!-- Edge case found in review: see tests/test_optimizations.cpp EdgeScenes -->
<scene>
  <camera>
    <eye x="0" y="0" z="0"/> <target x="0" y="0" z="1"/> <up x="0" y="1" z="0"/>
    <plane near="1.0" far="100.0"/>
    <fov value="60"/>
  </camera>
  <background r="0.2" g="0.3" b="0.4"/>
  <light>
    <position x="3" y="4" z="2"/>
    <ambient r="0.1" g="0.1" b="0.1"/> <diffuse r="0.6" g="0.6" b="0.6"/> <specular r="0.8" g="0.8" b="0.8"/>
    <attenuation constant="1" linear="0" quadric="0"/>
    <range value="2000"/>
  </light>
  <sphere> <position x="0" y="0" z="10"/> <radius value="50"/> <material name="gold"/> </sphere>
  <sphere> <position x="0.3" y="0" z="1"/> <radius value="0.5"/> <material name="silver"/> </sphere>
  <sphere> <position x="-0.4" y="0.2" z="0.2"/> <radius value="0.9"/> <material name="chrome"/> </sphere>
  <sphere> <position x="0" y="0" z="-3"/> <radius value="2.5"/> <material name="gold"/> </sphere>
  <sphere> <position x="2" y="-1" z="6"/> <radius value="1"/> <material name="chrome"/> </sphere>
  <sphere> <position x="2" y="-1" z="-6"/> <radius value="1"/> <material name="chrome"/> </sphere>
  <plane> <position x="0" y="-3" z="0"/> <normal a="0" b="1" c="0"/> <material name="silver"/> </plane>
</scene>
