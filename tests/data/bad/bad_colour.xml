<scene>
  <camera>
    <eye x="0" y="0" z="-10"/> <target x="0" y="0" z="0"/>
  </camera>
  <background r="0" g="-0.5" b="0"/>
</scene>
