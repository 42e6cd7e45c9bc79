<scene>
  <camera>
    <eye x="0" y="0" z="-10"/> <target x="0" y="0" z="0"/>
  </camera>
  <plane> <position x="0" y="0" z="0"/> <normal a="0" b="0" c="0"/> </plane>
</scene>
