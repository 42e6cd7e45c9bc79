<scene>
  <camera>
    <eye x="0" y="0"/> <target x="0" y="0" z="0"/>
  </camera>
</scene>
