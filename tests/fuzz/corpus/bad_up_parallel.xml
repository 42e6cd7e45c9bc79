<scene>
  <camera>
    <eye x="0" y="10" z="0"/> <target x="0" y="0" z="0"/>
    <up x="0" y="2" z="0"/>
  </camera>
</scene>
