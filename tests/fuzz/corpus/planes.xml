<scene>
  <camera>
    <eye x="0" y="0" z="-10"/> <target x="0" y="0" z="0"/>
  </camera>
  <plane> <position x="0" y="-1" z="0"/> <normal a="0" b="2" c="0"/> <material name="silver"/> </plane>
  <plane> <position x="0" y="0" z="5"/> <normal x="0" y="0" z="-3"/> <shadow cast="0" receive="0"/> </plane>
  <plane> <position x="1" y="0" z="0"/> <normal x="1" y="1" z="0"/> </plane>
</scene>
