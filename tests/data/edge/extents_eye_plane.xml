<!-- Edge case found in review: see tests/test_optimizations.cpp EdgeScenes -->
<scene>
  <camera>
    <eye x="0" y="0" z="0"/> <target x="0" y="0" z="1"/> <up x="0" y="1" z="0"/>
    <plane near="1.0" far="100.0"/>
    <fov value="0.5"/>
  </camera>
  <background r="0.2" g="0.3" b="0.4"/>
  <light>
    <position x="0" y="0" z="3"/>
    <ambient r="0.1" g="0.1" b="0.1"/> <diffuse r="0.6" g="0.6" b="0.6"/> <specular r="0.8" g="0.8" b="0.8"/>
    <attenuation constant="1" linear="0" quadric="0"/>
    <range value="2000"/>
  </light>
  <sphere> <position x="0" y="0" z="5"/> <radius value="4.99995"/> <material name="gold"/> </sphere>
</scene>
