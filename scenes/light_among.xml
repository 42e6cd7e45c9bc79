<!-- Regression scene (issue 14): a point light among the spheres, not far above them. A ring of
     eight spheres around the light at its height, a small sphere just beside it (shadow rays from
     the floor meet it near their tMax), an outer ring of mirrors; the light has linear and
     quadratic attenuation and a range; a weak second light far above. -->
<scene>
  <camera>
    <eye x="0" y="6" z="-13"/> <target x="0" y="0.6" z="0"/> <up x="0" y="1" z="0"/>
    <fov value="55"/>
  </camera>
  <background r="0.02" g="0.02" b="0.05"/>
  <material name="matte"> <ambient r="0.05" g="0.05" b="0.05"/> <diffuse r="0.8" g="0.7" b="0.6"/> <specular r="0.1" g="0.1" b="0.1"/> <shininess value="4"/> <reflection value="0"/> </material>
  <material name="clay"> <ambient r="0.08" g="0.04" b="0.04"/> <diffuse r="0.9" g="0.35" b="0.25"/> <specular r="0.6" g="0.6" b="0.6"/> <shininess value="32"/> <reflection value="0.1"/> </material>
  <material name="mirror"> <ambient r="0.02" g="0.02" b="0.03"/> <diffuse r="0.2" g="0.25" b="0.35"/> <specular r="0.9" g="0.9" b="0.9"/> <shininess value="80"/> <reflection value="0.6"/> </material>
  <light> <position x="0" y="1.1" z="0"/> <ambient r="0.02" g="0.02" b="0.02"/> <diffuse r="1.6" g="1.5" b="1.3"/> <specular r="1" g="1" b="1"/>
    <attenuation constant="0.4" linear="0.15" quadric="0.05"/> <range value="25"/> </light>
  <light> <position x="6" y="14" z="-9"/> <ambient r="0" g="0" b="0"/> <diffuse r="0.15" g="0.15" b="0.2"/> <specular r="0.2" g="0.2" b="0.2"/> </light>
  <plane> <position x="0" y="0" z="0"/> <normal a="0" b="1" c="0"/> <material name="matte"/> </plane>
  <sphere> <position x="2.1561" y="0.7" z="0.4371"/> <radius value="0.7"/> <material name="clay"/> </sphere>
  <sphere> <position x="1.2156" y="0.7" z="1.8337"/> <radius value="0.7"/> <material name="clay"/> </sphere>
  <sphere> <position x="-0.4371" y="0.7" z="2.1561"/> <radius value="0.7"/> <material name="clay"/> </sphere>
  <sphere> <position x="-1.8337" y="0.7" z="1.2156"/> <radius value="0.7"/> <material name="clay"/> </sphere>
  <sphere> <position x="-2.1561" y="0.7" z="-0.4371"/> <radius value="0.7"/> <material name="clay"/> </sphere>
  <sphere> <position x="-1.2156" y="0.7" z="-1.8337"/> <radius value="0.7"/> <material name="clay"/> </sphere>
  <sphere> <position x="0.4371" y="0.7" z="-2.1561"/> <radius value="0.7"/> <material name="clay"/> </sphere>
  <sphere> <position x="1.8337" y="0.7" z="-1.2156"/> <radius value="0.7"/> <material name="clay"/> </sphere>
  <sphere> <position x="0.55" y="1.2" z="-0.35"/> <radius value="0.25"/> <material name="clay"/> </sphere>
  <sphere> <position x="4.3879" y="1.2" z="2.3971"/> <radius value="1.2"/> <material name="mirror"/> </sphere>
  <sphere> <position x="0.1180" y="1.2" z="4.9986"/> <radius value="1.2"/> <material name="mirror"/> </sphere>
  <sphere> <position x="-4.2699" y="1.2" z="2.6015"/> <radius value="1.2"/> <material name="mirror"/> </sphere>
  <sphere> <position x="-4.3879" y="1.2" z="-2.3971"/> <radius value="1.2"/> <material name="mirror"/> </sphere>
  <sphere> <position x="-0.1180" y="1.2" z="-4.9986"/> <radius value="1.2"/> <material name="mirror"/> </sphere>
  <sphere> <position x="4.2699" y="1.2" z="-2.6015"/> <radius value="1.2"/> <material name="mirror"/> </sphere>
</scene>
