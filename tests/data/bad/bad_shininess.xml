<scene>
  <camera>
    <eye x="0" y="0" z="-10"/> <target x="0" y="0" z="0"/>
  </camera>
  <material name="dull">
    <shininess value="-1"/>
  </material>
</scene>
