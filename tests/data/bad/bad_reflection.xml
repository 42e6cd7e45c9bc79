<scene>
  <camera>
    <eye x="0" y="0" z="-10"/> <target x="0" y="0" z="0"/>
  </camera>
  <material name="shiny">
    <reflection value="1.5"/>
  </material>
</scene>
