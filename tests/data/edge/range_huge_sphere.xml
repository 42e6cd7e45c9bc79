<!-- Edge case found in review: see tests/test_optimizations.cpp EdgeScenes -->
<scene>
  <camera>
    <eye x="70712.80" y="70712.80" z="2"/> <target x="70710.68" y="70710.68" z="0"/> <up x="0" y="0" z="1"/>
    <plane near="0.1" far="100.0"/>
    <fov value="8"/>
  </camera>
  <light>
    <position x="70711.3828" y="70711.3828" z="0"/>
    <ambient r="0.1" g="0.1" b="0.1"/> <diffuse r="0.6" g="0.6" b="0.6"/> <specular r="0.8" g="0.8" b="0.8"/>
    <attenuation constant="1" linear="0" quadric="0"/>
    <range value="0.999"/>
  </light>
  <sphere> <position x="0" y="0" z="0"/> <radius value="100000"/> <material name="silver"/> </sphere>
</scene>
